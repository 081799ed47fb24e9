<!--
  gyro-rig: a vertical gyro (gyro horizon, artificial horizon) with an erection system, on the
  deck of models/directional_gyro.xml. The directional gyro's rotor and gimbals turned on end:
  the spin axis is held vertical, and the gimbal angles read the deck's pitch and roll.

  Frames as in models/directional_gyro.xml: MuJoCo's world is inertial and at t = 0 the local
  level frame, ENU (x East, y North, z Up); the rig drives the deck chain exactly along the
  prescribed trajectory (huge armature, feed-forward torque; docs/physics.md#exact-deck-motion).

  Chain: world → vehicle (slides east, north, up, at the rolling centre)
               → heading (hinge yaw about −Up: positive = clockwise, like a heading)
               → pitch_frame (hinge pitch about the ship's starboard axis: positive = bow up)
               → deck (hinge roll about the bow axis: positive = starboard down)
               → instrument (fixed, `offset_m` above the rolling centre along the deck normal)
               → outer_gimbal (hinge "outer" about −bow: the roll gimbal; its angle is the
                               indicated roll)
               → housing      (hinge "inner" about −starboard of the roll gimbal: the pitch
                               gimbal, the rotor's case; its angle is the indicated pitch)
               → rotor        (hinge "spin" about the case's z: H = J·Ω points Up)

  The gimbal order (roll outside, pitch inside) undoes the deck's attitude
  Rz(−ψ)·Rx(θ)·Ry(φ) exactly: with the outer angle φ and the inner angle θ the case's attitude
  is Rz(−ψ), spin axis vertical, so the two gimbal angles are the indicated roll and pitch
  (docs/vertical-gyro.md#the-instrument). The erection torquers act on the two gimbal axes;
  the erection sensor (the site erection_sensor, an accelerometer on the case at the gimbal
  centre) reads the apparent vertical in the case's axes. Every centre of mass is on the gimbal
  centre. Contacts are off; geoms are for display only. Units: SI (m, kg, s, rad).
-->
<mujoco model="vertical_gyro">
  <compiler angle="radian" autolimits="true"/>

  <!-- RK4 at dt = 2 ms: ω_n·dt = 0.25 for the 125 rad/s nutation (as the directional gyro's);
       the rig overrides timestep and integrator from the scenario. No contacts, limits or
       equality constraints: the constraint solver is off. g = 9.81 m/s². -->
  <option timestep="0.002" integrator="RK4" gravity="0 0 -9.81">
    <flag contact="disable" constraint="disable" equality="disable" frictionloss="disable"
          limit="disable" warmstart="disable"/>
  </option>

  <visual>
    <global offwidth="1280" offheight="960"/>
  </visual>

  <default>
    <geom contype="0" conaffinity="0" group="0"/>
    <!-- Deck drive: huge armature, no passive terms; the motor carries the feed-forward torque. -->
    <default class="deck_joint">
      <joint armature="1e10" damping="0"/>
    </default>
    <!-- Its gear equals the armature, so the control is the commanded acceleration. -->
    <default class="deck_drive">
      <motor gear="1e10"/>
    </default>
  </default>

  <!-- Rotor speed Ω (rad/s) that the spin motor holds. -->
  <custom>
    <numeric name="rotor_speed_rad_s" data="2500"/>
  </custom>

  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.30 0.33 0.36" rgb2="0.25 0.28 0.31"
             width="256" height="256"/>
    <material name="deckmat" texture="grid" texrepeat="3 6"/>
  </asset>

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
            <!-- The deck's own inertia is irrelevant next to the 1e10 armature. -->
            <inertial pos="0 0 0" mass="100" diaginertia="100 30 120"/>
            <site name="rolling_centre" pos="0 0 0" size="0.05" rgba="1 0.6 0 1"/>
            <geom name="deck_plate" type="box" size="1.5 3 0.05" pos="0 0 -0.05" material="deckmat"/>
            <geom name="bow_marker" type="box" size="0.3 0.1 0.06" pos="0 2.9 0.02" rgba="0.8 0.2 0.2 1"/>
            <geom name="mast" type="cylinder" fromto="0 0 0 0 0 1.9" size="0.04" rgba="0.55 0.55 0.6 1"/>

            <!-- Instrument case: `offset_m` (z_c) above the rolling centre; the paper's 2 m. -->
            <body name="instrument" pos="0 0 2">
              <inertial pos="0 0 0" mass="2" diaginertia="0.01 0.01 0.01"/>
              <site name="gimbal_centre" pos="0 0 0" size="0.005" rgba="1 1 0 1"/>
              <geom name="case_base" type="box" size="0.09 0.09 0.005" pos="0 0 -0.095" rgba="0.2 0.2 0.22 1"/>

              <!-- Roll gimbal (outer): axis −bow, so that its angle is the indicated roll
                   (starboard down positive). 0.2 kg, 2e-4 kg·m² about each axis (the
                   directional gyro's ring frame). Bearing damping 5e-5 N·m·s/rad: a quarter of
                   the directional gyro's, enough to damp the nutation against the fastest
                   proportional erection (docs/vertical-gyro.md#parameters) and small enough
                   that its drag at a turn's roll-in, c·φ/H, stays 1e-3 rad per rad of bank. -->
              <body name="outer_gimbal" pos="0 0 0">
                <joint name="outer" type="hinge" axis="0 -1 0" damping="5e-5"/>
                <inertial pos="0 0 0" mass="0.2" diaginertia="2e-4 2e-4 2e-4"/>
                <geom name="outer_ring_bow" type="cylinder" fromto="0 0.065 0 0 0.075 0" size="0.012" rgba="0.75 0.6 0.2 1"/>
                <geom name="outer_ring_stern" type="cylinder" fromto="0 -0.075 0 0 -0.065 0" size="0.012" rgba="0.75 0.6 0.2 1"/>
                <geom name="outer_side_e" type="box" size="0.004 0.07 0.01" pos="0.07 0 0" rgba="0.75 0.6 0.2 1"/>
                <geom name="outer_side_w" type="box" size="0.004 0.07 0.01" pos="-0.07 0 0" rgba="0.75 0.6 0.2 1"/>
                <geom name="outer_bar_bow" type="box" size="0.074 0.004 0.01" pos="0 0.07 0" rgba="0.75 0.6 0.2 1"/>
                <geom name="outer_bar_stern" type="box" size="0.074 0.004 0.01" pos="0 -0.07 0" rgba="0.75 0.6 0.2 1"/>

                <!-- Pitch gimbal (inner) = the rotor's case: axis −starboard, so that its
                     angle is the indicated pitch (bow up positive). 0.15 kg, 3e-4 kg·m² about
                     x and y, 2e-4 about the spin axis (the directional gyro's housing, turned
                     on end). With the rotor: I_inner = 3.12e-4, I_outer = 5.12e-4 kg·m²,
                     nutation ω_n = H/√(I_inner·I_outer) = 125.1 rad/s. -->
                <body name="housing" pos="0 0 0">
                  <joint name="inner" type="hinge" axis="-1 0 0" damping="5e-5"/>
                  <inertial pos="0 0 0" mass="0.15" diaginertia="3e-4 3e-4 2e-4"/>
                  <!-- The erection sensor: the apparent vertical at the gimbal centre, in the
                       case's axes (x ≈ starboard, y ≈ bow, z = spin axis). -->
                  <site name="erection_sensor" pos="0 0 0" size="0.004" rgba="0 1 1 1"/>
                  <geom name="housing_case" type="cylinder" fromto="0 0 -0.03 0 0 0.03" size="0.045" rgba="0.35 0.45 0.6 0.35"/>
                  <geom name="housing_trunnion_e" type="cylinder" fromto="0.045 0 0 0.066 0 0" size="0.006" rgba="0.35 0.45 0.6 1"/>
                  <geom name="housing_trunnion_w" type="cylinder" fromto="-0.066 0 0 -0.045 0 0" size="0.006" rgba="0.35 0.45 0.6 1"/>
                  <!-- The horizon bar, fixed to the case: what the pilot's display draws. -->
                  <geom name="horizon_bar" type="box" size="0.06 0.002 0.002" pos="0 0.05 0" rgba="0.95 0.95 0.95 1"/>

                  <!-- Rotor: the directional gyro's brass disc (0.10 kg, r = 20 mm, 16 mm
                       thick): J = 2.0e-5 kg·m² about the spin axis, 1.2e-5 transverse;
                       Ω = 2500 rad/s gives H = J·Ω = 0.05 N·m·s. -->
                  <body name="rotor" pos="0 0 0">
                    <joint name="spin" type="hinge" axis="0 0 1" damping="0"/>
                    <inertial pos="0 0 0" mass="0.10" diaginertia="1.2e-5 1.2e-5 2.0e-5"/>
                    <geom name="rotor_disc" type="cylinder" fromto="0 0 -0.008 0 0 0.008" size="0.02" rgba="0.85 0.7 0.3 1"/>
                    <geom name="rotor_mark" type="box" size="0.019 0.003 0.0085" pos="0 0 0" rgba="0.2 0.1 0.05 1"/>
                  </body>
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
    <!-- Spin motor: a velocity servo holding Ω; kv = 2e-3 N·m·s/rad: J/kv = 10 ms, rate
         kv/J = 100 rad/s (the directional gyro's). -->
    <velocity name="spin_motor" joint="spin" kv="2e-3"/>
    <!-- Erection torquers (N·m, right-handed about each joint's axis): the one on the roll
         gimbal's axis precesses the spin axis in pitch, the one on the pitch gimbal's axis in
         roll. -->
    <motor name="outer_torquer" joint="outer" gear="1"/>
    <motor name="inner_torquer" joint="inner" gear="1"/>
  </actuator>

  <sensor>
    <accelerometer name="erection_accel" site="erection_sensor"/>
    <gyro name="case_rate" site="erection_sensor"/>
    <jointpos name="roll_indication" joint="outer"/>
    <jointpos name="pitch_indication" joint="inner"/>
  </sensor>
</mujoco>
