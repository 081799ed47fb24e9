<!--
  gyro-rig: the twin-gyro marine compass (the Anschütz design), a pendulous gyro-sphere with
  two rotors at ±α from its North–South axis, linked so that they turn equally and oppositely.

  Frames, the deck chain and the case as in models/gyrocompass.xml (the rig drives the deck
  exactly along the prescribed trajectory over the rotating Earth; the world is inertial).

  Chain: … deck → instrument (the case, `offset_m` above the rolling centre) → sphere (ball
         joint "sphere": the gyro-sphere floating in its liquid) → two rotor frames, East and
         West of the centre (hinges "link_east", "link_west" about the sphere's vertical z)
         → a rotor in each (hinges "spin_east", "spin_west"), the spin axes in the sphere's
         horizontal plane at +α and −α from its North axis y (α = 45°).

  The rotors' angular momenta add to H_eff = 2·H·cos α along the sphere's y axis (the card's
  North): the sphere seeks the meridian as the single-gyro compass does, with H_eff. Across y
  they cancel — but when the sphere turns about y, each rotor is precessed about the vertical,
  the two the opposite ways: the linkage lets them (the equality constraint "linkage":
  link_east = −link_west) and its spring holds them (the fixed tendon "linkage": the scissor
  angle ε = (link_east − link_west)/2 with stiffness K and damping b). The pair's gyroscopic
  coupling, 2·H·sin α between the sphere's turn about y and the scissor, makes the sphere stiff
  about its North–South axis too: the deck's accelerations no longer swing it there, and the
  intercardinal rolling error goes (docs/gyrocompass.md#the-twin-gyro-compass).

  The sphere is bottom-heavy: the rig sets its centre of mass l = P/(m·g) below the joint from
  the design (with H_eff) and applies the damping torque −D·θ about the vertical, as for the
  single-gyro pendulous design. The rotor frames and rotors have their centres of mass at the
  joint's height, so they add no pendulosity. Contacts and joint limits are off; the
  constraints are on for the linkage alone. Geoms are for display only. Units: SI.
-->
<mujoco model="gyrocompass_twin">
  <compiler angle="radian" autolimits="true"/>

  <!-- RK4 at dt = 5 ms: the fastest modes are the deck drive's PD (100 rad/s: ω·dt = 0.5, the
       rig's bound), the sphere's turn about y against the scissor ≈ 2·H·sin α/√(B·2·J_f)
       (61 rad/s), the linkage constraint's own (solref 0.02 s: ≈ 50 rad/s, critically damped)
       and the nutation H_eff/√(A·C) (34 rad/s). The constraint solver has the linkage's one
       equality row: its cost is quadratic, so Newton's first iteration is its solution
       (iterations="1"); the rig sets its tolerance to 0, since the stopping test is scaled by
       the model's mean inertia, which the deck's 1e10 armature inflates so far that the solver
       would stop before its first iteration and leave the frames unlinked. -->
  <option timestep="0.005" integrator="RK4" gravity="0 0 -9.81" iterations="1" tolerance="0">
    <flag contact="disable" frictionloss="disable" limit="disable" warmstart="disable"/>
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

  <!-- Rotor speed Ω (rad/s) that the spin motors hold. -->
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
            <!-- The binnacle: the case `offset_m` above the rolling centre. -->
            <body name="instrument" pos="0 0 2">
              <inertial pos="0 0 0" mass="20" diaginertia="1 1 1"/>
              <geom name="binnacle" type="cylinder" fromto="0 0 -1.9 0 0 -0.3" size="0.12" rgba="0.55 0.55 0.6 1"/>
              <!-- Gyro-sphere: 2 kg, its centre of mass l below the joint (the rig sets l; the
                   7.6 mm here is the Schuler design at 45° N with H_eff = 5 N·m·s), inertia
                   0.095/0.10/0.095 kg·m² about its centre of mass, the liquid's drag 3e-4
                   N·m·s/rad on its turning in the case (the ball joint's damping), as the
                   single-gyro sphere. -->
              <body name="sphere" pos="0 0 0">
                <joint name="sphere" type="ball" damping="3e-4"/>
                <inertial pos="0 0 -0.0076" mass="2" diaginertia="0.095 0.1 0.095"/>
                <geom name="sphere_shell" type="sphere" size="0.25" rgba="0.35 0.45 0.6 0.3"/>
                <geom name="north_mark" type="capsule" fromto="0 0.1 0 0 0.27 0" size="0.015" rgba="0.9 0.2 0.2 1"/>
                <geom name="card" type="cylinder" fromto="0 0 -0.005 0 0 0.005" size="0.26" rgba="0.9 0.9 0.85 0.4"/>
                <!-- Rotor frames (the rotors' cases with the linkage's arms): 0.6 kg each,
                     0.018 kg·m² about their hinge (the sphere's vertical through them), 0.12 m
                     East and West of the joint. Each carries its rotor: 0.8 kg, J = 0.0035355
                     kg·m² about its spin axis (0.0022 across), Ω = 1000 rad/s: H = 3.5355
                     N·m·s each, H_eff = 2·H·cos 45° = 5 N·m·s along y. The East rotor's spin
                     axis is at +45° (North-East), the West rotor's at −45°. -->
                <body name="frame_east" pos="0.12 0 0">
                  <joint name="link_east" type="hinge" axis="0 0 1" damping="0"/>
                  <inertial pos="0 0 0" mass="0.6" diaginertia="0.01 0.01 0.018"/>
                  <geom name="frame_east_ring" type="cylinder" fromto="0 0 -0.01 0 0 0.01" size="0.105" rgba="0.5 0.5 0.55 0.6"/>
                  <body name="rotor_east" pos="0 0 0" euler="0 0 -0.7853981633974483">
                    <joint name="spin_east" type="hinge" axis="0 1 0" damping="0"/>
                    <inertial pos="0 0 0" mass="0.8" diaginertia="0.0022 0.0035355 0.0022"/>
                    <geom name="rotor_east_disc" type="cylinder" fromto="0 -0.025 0 0 0.025 0" size="0.085" rgba="0.85 0.7 0.3 1"/>
                    <geom name="rotor_east_mark" type="box" size="0.01 0.026 0.075" rgba="0.2 0.1 0.05 1"/>
                  </body>
                </body>
                <body name="frame_west" pos="-0.12 0 0">
                  <joint name="link_west" type="hinge" axis="0 0 1" damping="0"/>
                  <inertial pos="0 0 0" mass="0.6" diaginertia="0.01 0.01 0.018"/>
                  <geom name="frame_west_ring" type="cylinder" fromto="0 0 -0.01 0 0 0.01" size="0.105" rgba="0.5 0.5 0.55 0.6"/>
                  <body name="rotor_west" pos="0 0 0" euler="0 0 0.7853981633974483">
                    <joint name="spin_west" type="hinge" axis="0 1 0" damping="0"/>
                    <inertial pos="0 0 0" mass="0.8" diaginertia="0.0022 0.0035355 0.0022"/>
                    <geom name="rotor_west_disc" type="cylinder" fromto="0 -0.025 0 0 0.025 0" size="0.085" rgba="0.85 0.7 0.3 1"/>
                    <geom name="rotor_west_mark" type="box" size="0.01 0.026 0.075" rgba="0.2 0.1 0.05 1"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <!-- The linkage: the two frames turn equally and oppositely (an equality constraint, soft
       as MuJoCo's are: its violation decays with a 0.02-s time constant, critically damped),
       and a spring with a dashpot holds the scissor angle ε = (link_east − link_west)/2 at
       its rest (the fixed tendon: stiffness K = 0.5 N·m/rad, damping b = 4 N·m·s/rad on ε;
       the rig sets them from compass.linkage_*). -->
  <equality>
    <joint name="linkage" joint1="link_east" joint2="link_west" polycoef="0 -1 0 0 0"/>
  </equality>
  <tendon>
    <fixed name="linkage" stiffness="0.5" damping="4">
      <joint joint="link_east" coef="0.5"/>
      <joint joint="link_west" coef="-0.5"/>
    </fixed>
  </tendon>

  <actuator>
    <motor name="drive_east" joint="east" class="deck_drive"/>
    <motor name="drive_north" joint="north" class="deck_drive"/>
    <motor name="drive_up" joint="up" class="deck_drive"/>
    <motor name="drive_yaw" joint="yaw" class="deck_drive"/>
    <motor name="drive_pitch" joint="pitch" class="deck_drive"/>
    <motor name="drive_roll" joint="roll" class="deck_drive"/>
    <!-- Spin motors: velocity servos holding Ω; kv = 0.035 N·m·s/rad: rate kv/J = 10 rad/s,
         as the single-gyro compass's. -->
    <velocity name="spin_motor_east" joint="spin_east" kv="0.035355"/>
    <velocity name="spin_motor_west" joint="spin_west" kv="0.035355"/>
  </actuator>
</mujoco>
