<!--
  rate-gyro example: the rate gyro of a turn indicator on the rig's deck.

  Frames as in the rig's own models (models/gyrocompass.xml): MuJoCo's world is inertial and at
  t = 0 the local level frame, ENU (x East, y North, z Up); the rig drives the deck chain
  exactly along the prescribed trajectory over the rotating Earth (huge armature, feed-forward
  torque: src/physics/deck_drive.rs), so the vehicle's turn and the Earth's rotation reach the
  gyro as real motion of its case.

  Chain: world → vehicle (slides east, north, up) → heading (yaw about −Up) → pitch_frame
         (pitch about starboard) → deck (roll about the bow) → instrument (the case, offset_m
         above the rolling centre; the rig sets its height) → gimbal (hinge "gimbal" about the
         case's x, the vehicle's lateral (pitch) axis, held by a spring k and a damper c)
         → rotor (hinge "spin" about the gimbal's y, the bow: H = J·Ω fore and aft).

  A turn at rate ω about the case's vertical turns H, which takes a torque H·ω·cos θ about the
  gimbal axis; the spring gives it at the deflection θ where k·θ = H·ω·cos θ
  (docs/instruments.md). The gimbal and the rotor are balanced (their centres of mass
  on the gimbal axis), so gravity and the deck's accelerations put no torque on the gimbal.
  Contacts are off; geoms are for display only. Units: SI (m, kg, s, rad).
-->
<mujoco model="rate_gyro">
  <compiler angle="radian" autolimits="true"/>

  <!-- RK4 at dt = 1 ms: ω_n = √(k/I) = 12.0 rad/s gives ω_n·dt = 0.012, the deck drive's PD
       bandwidth 100 rad/s gives 0.1. The rig overrides timestep and integrator from the
       scenario. -->
  <option timestep="0.001" integrator="RK4" gravity="0 0 -9.81">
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

  <!-- Rotor speed Ω (rad/s) relative to the gimbal at the start (the rotor runs free: no torque
       acts about its axis, so its H is kept). -->
  <custom>
    <numeric name="rotor_speed_rad_s" data="400"/>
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
            <!-- The instrument's case, offset_m above the rolling centre. -->
            <body name="instrument" pos="0 0 1">
              <inertial pos="0 0 0" mass="0.5" diaginertia="1e-3 1e-3 1e-3"/>
              <geom name="case" type="box" size="0.05 0.05 0.05" rgba="0.2 0.2 0.22 0.3"/>
              <!-- Gimbal: a ring about the lateral axis x, 0.04 kg, 2e-5 kg·m² about x. Its
                   spring and damper: k = 0.01 N·m/rad, c = 6.7e-4 N·m·s/rad (ζ = 0.40 with
                   I = 7e-5 kg·m²). -->
              <body name="gimbal" pos="0 0 0">
                <joint name="gimbal" type="hinge" axis="1 0 0" stiffness="0.01" springref="0" damping="6.7e-4"/>
                <inertial pos="0 0 0" mass="0.04" diaginertia="2e-5 3e-5 3e-5"/>
                <geom name="ring" type="cylinder" fromto="-0.035 0 0 0.035 0 0" size="0.004" rgba="0.6 0.6 0.65 1"/>
                <!-- Rotor: 0.1 kg, J = 1e-4 kg·m² about its spin axis y, 5e-5 transverse;
                     Ω = 400 rad/s gives H = 0.04 N·m·s. -->
                <body name="rotor" pos="0 0 0">
                  <joint name="spin" type="hinge" axis="0 1 0" damping="0"/>
                  <inertial pos="0 0 0" mass="0.1" diaginertia="5e-5 1e-4 5e-5"/>
                  <geom name="rotor_disc" type="cylinder" fromto="0 -0.01 0 0 0.01 0" size="0.03" rgba="0.85 0.7 0.3 1"/>
                  <geom name="rotor_mark" type="box" size="0.003 0.011 0.028" rgba="0.2 0.1 0.05 1"/>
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
  </actuator>
</mujoco>
