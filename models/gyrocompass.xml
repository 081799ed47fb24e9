<!--
  gyro-rig: a marine gyro-compass, a pendulous (bottom-heavy) gyro-sphere on the rolling deck.

  Frames as in models/directional_gyro.xml: MuJoCo's world is inertial and at t = 0 the local
  level frame, ENU (x East, y North, z Up); the rig drives the deck chain exactly along the
  prescribed trajectory over the rotating Earth (huge armature, feed-forward torque), so the
  Earth's rotation and the vehicle's transport reach the sphere as real motion of its case.

  Chain: world → vehicle (slides East, North, Up) → heading (yaw about −Up) → pitch_frame
         (pitch about starboard) → deck (roll about the bow) → instrument (the case, `offset_m`
         above the rolling centre; the rig sets its height) → sphere (ball joint "sphere" at
         the case centre: free in all three axes, as a gyro-sphere floating in its liquid)
         → rotor (hinge "spin" about the sphere's y: H = J·Ω along the spin axis, North).

  The sphere is bottom-heavy: its centre of mass hangs l below the ball joint, so a tilt θ of
  the spin axis makes the pendulous torque P·θ about the East–West axis, P = m·g·l, which
  precesses the spin axis towards the meridian. The rig sets l from the scenario's design
  (`[compass]`: period and latitude, docs/gyrocompass.md#the-design) and applies the damping
  torque about the vertical, −D·θ, through the sphere's applied wrench (an electrical torquer
  driven by the sphere's level pick-off). Contacts are off; geoms are for display only.
  Units: SI (m, kg, s, rad).
-->
<mujoco model="gyrocompass">
  <compiler angle="radian" autolimits="true"/>

  <!-- RK4 at dt = 5 ms: the nutation ω_n = H/√(A·C) = 51 rad/s gives ω_n·dt = 0.26 (the
       directional gyro's 0.25), and the deck drive's PD bandwidth 100 rad/s gives 0.5, the
       rig's bound. The rig overrides timestep and integrator from the scenario. -->
  <option timestep="0.005" integrator="RK4" gravity="0 0 -9.81">
    <flag contact="disable" constraint="disable" equality="disable" frictionloss="disable"
          limit="disable" warmstart="disable"/>
  </option>

  <default>
    <geom contype="0" conaffinity="0" group="0"/>
    <default class="deck_joint">
      <joint armature="1e10" damping="0"/>
    </default>
    <default class="deck_drive">
      <motor gear="1e10"/>
    </default>
  </default>

  <!-- Rotor speed Ω (rad/s) that the spin motor holds. -->
  <custom>
    <numeric name="rotor_speed_rad_s" data="1000"/>
  </custom>

  <worldbody>
    <light name="sun" pos="0 -4 8" dir="0 0.4 -1" directional="true"/>
    <body name="vehicle" pos="0 0 0">
      <joint name="east" class="deck_joint" type="slide" axis="1 0 0"/>
      <joint name="north" class="deck_joint" type="slide" axis="0 1 0"/>
      <joint name="up" class="deck_joint" type="slide" axis="0 0 1"/>
      <inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/>
      <body name="heading" pos="0 0 0">
        <joint name="yaw" class="deck_joint" type="hinge" axis="0 0 -1"/>
        <inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/>
        <body name="pitch_frame" pos="0 0 0">
          <joint name="pitch" class="deck_joint" type="hinge" axis="1 0 0"/>
          <inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/>
          <body name="deck" pos="0 0 0">
            <joint name="roll" class="deck_joint" type="hinge" axis="0 1 0"/>
            <inertial pos="0 0 0" mass="100" diaginertia="100 30 120"/>
            <geom name="deck_plate" type="box" size="1.5 3 0.05" pos="0 0 -0.05" rgba="0.3 0.33 0.36 1"/>
            <geom name="bow_marker" type="box" size="0.3 0.1 0.06" pos="0 2.9 0.02" rgba="0.8 0.2 0.2 1"/>
            <!-- The binnacle: the case `offset_m` above the rolling centre (the paper's 2 m). -->
            <body name="instrument" pos="0 0 2">
              <inertial pos="0 0 0" mass="20" diaginertia="1 1 1"/>
              <geom name="binnacle" type="cylinder" fromto="0 0 -1.9 0 0 -0.3" size="0.12" rgba="0.55 0.55 0.6 1"/>
              <!-- Gyro-sphere: 2 kg, its centre of mass l below the joint (the rig sets l; the
                   7.6 mm here is the Schuler design at 45° N), inertia 0.095/0.10/0.095 kg·m²
                   about its centre of mass (a 0.25 m sphere with its frame and fluid). The ball
                   joint's damping 3e-4 N·m·s/rad is the liquid's viscous drag on the sphere
                   turning in its case: it damps the nutation (the damping torque alone makes
                   it grow at ≈ D/(2H), the drag damps it at c·(A + C)/(2·A·C): c must exceed
                   ≈ D·A·C/(H·(A + C)) = 4e-5) and changes the
                   swing's damping by 0.2 % (docs/gyrocompass.md#inertia-and-drag). -->
              <body name="sphere" pos="0 0 0">
                <joint name="sphere" type="ball" damping="3e-4"/>
                <inertial pos="0 0 -0.0076" mass="2" diaginertia="0.095 0.1 0.095"/>
                <geom name="sphere_shell" type="sphere" size="0.25" rgba="0.35 0.45 0.6 0.3"/>
                <geom name="north_mark" type="capsule" fromto="0 0.1 0 0 0.27 0" size="0.015" rgba="0.9 0.2 0.2 1"/>
                <geom name="card" type="cylinder" fromto="0 0 -0.005 0 0 0.005" size="0.26" rgba="0.9 0.9 0.85 0.4"/>
                <!-- Rotor: 1 kg, J = 0.005 kg·m² about its spin axis (y), 0.003 transverse;
                     Ω = 1000 rad/s gives H = 5 N·m·s. -->
                <body name="rotor" pos="0 0 0">
                  <joint name="spin" type="hinge" axis="0 1 0" damping="0"/>
                  <inertial pos="0 0 0" mass="1" diaginertia="0.003 0.005 0.003"/>
                  <geom name="rotor_disc" type="cylinder" fromto="0 -0.03 0 0 0.03 0" size="0.1" rgba="0.85 0.7 0.3 1"/>
                  <geom name="rotor_mark" type="box" size="0.01 0.031 0.09" rgba="0.2 0.1 0.05 1"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="drive_east" joint="east" class="deck_drive"/>
    <motor name="drive_north" joint="north" class="deck_drive"/>
    <motor name="drive_up" joint="up" class="deck_drive"/>
    <motor name="drive_yaw" joint="yaw" class="deck_drive"/>
    <motor name="drive_pitch" joint="pitch" class="deck_drive"/>
    <motor name="drive_roll" joint="roll" class="deck_drive"/>
    <!-- Spin motor: velocity servo holding Ω; kv = 0.05 N·m·s/rad: time constant J/kv = 0.1 s,
         rate kv/J = 10 rad/s. -->
    <velocity name="spin_motor" joint="spin" kv="0.05"/>
  </actuator>
</mujoco>
