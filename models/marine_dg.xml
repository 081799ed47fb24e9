<!--
  gyro-rig: a heavier marine directional gyroscope, a second instrument on the same rig.

  The same body tree, names and axes as models/directional_gyro.xml (the rig's model contract,
  docs/model.md#the-contract-a-model-must-meet); other masses, inertias, angular momentum and
  bearings:
    rotor   0.5 kg steel disc, r = 35 mm, 20 mm thick: J = ½·m·r² = 3.0625e-4 kg·m² (spin),
            ¼·m·r² + m·h²/12 = 1.698e-4 (transverse); Ω = 2500 rad/s: H = 0.7656 N·m·s (15× the
            aviation DG);
    housing 1.2 kg, 3e-3 (x), 2e-3 (y, spin axis), 3e-3 (z) kg·m²;
    outer   1.5 kg, 3e-3 kg·m² about each axis;
    I_inner = 3.17e-3, I_outer = 6.17e-3 kg·m²: nutation ω_n = H/√(I_inner·I_outer) = 173 rad/s
            (ω_n·dt = 0.35 at 2 ms);
    bearings 1e-3 N·m·s/rad: the nutation decays at ≈ (c/I_inner + c/I_outer)/2 = 0.24 1/s,
            above the +ε/2 = 0.05 1/s that positional correction drives it at
            (docs/physics.md#nutation-and-bearing-damping);
    spin servo kv = 3.0625e-2 N·m·s/rad: J/kv = 10 ms as the aviation DG.
  Deck chain, pendulum, sensors and actuators as in the built-in model.
-->
<mujoco model="marine_dg">
  <compiler angle="radian" autolimits="true"/>

  <!-- RK4 at dt = 2 ms: ω_n·dt = 0.35 for the 173 rad/s nutation; the rig overrides timestep
       and integrator from the scenario. Contacts and the constraint solver are off, as in the
       built-in model (the rig switches the solver on for bearing friction). -->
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
    <!-- Its gear equals the armature, so the control is the commanded acceleration
         (m/s², rad/s²) and stays far below MuJoCo's 1e10 limit on control values. -->
    <default class="deck_drive">
      <motor gear="1e10"/>
    </default>
  </default>

  <!-- Rotor speed Ω (rad/s) that the spin motor holds; the scenario's gyro.rotor_speed_rad_s
       overrides it. -->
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
    <!-- Rolling centre: origin of the vehicle body. -->
    <body name="vehicle" pos="0 0 0">
      <!-- Translation of the rolling centre in the world: vehicle acceleration and heave. -->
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
            <!-- Mast carrying the instrument; its length is redrawn to match offset_m. -->
            <geom name="mast" type="cylinder" fromto="0 0 0 0 0 1.9" size="0.04" rgba="0.55 0.55 0.6 1"/>

            <!-- Instrument case: `offset_m` (z_c) above the rolling centre; the paper's 2 m. -->
            <body name="instrument" pos="0 0 2">
              <inertial pos="0 0 0" mass="2" diaginertia="0.01 0.01 0.01"/>
              <site name="gimbal_centre" pos="0 0 0" size="0.005" rgba="1 1 0 1"/>
              <geom name="case_base" type="box" size="0.09 0.09 0.005" pos="0 0 -0.095" rgba="0.2 0.2 0.22 1"/>

              <!-- Outer gimbal: axis = deck normal; 1.5 kg, 3e-3 kg·m²; bearing damping 1e-3 N·m·s/rad (header). -->
              <body name="outer_gimbal" pos="0 0 0">
                <joint name="outer" type="hinge" axis="0 0 1" damping="1e-3"/>
                <inertial pos="0 0 0" mass="1.5" diaginertia="3e-3 3e-3 3e-3"/>
                <geom name="outer_ring_top" type="cylinder" fromto="0 0 0.065 0 0 0.075" size="0.012" rgba="0.75 0.6 0.2 1"/>
                <geom name="outer_ring_bottom" type="cylinder" fromto="0 0 -0.075 0 0 -0.065" size="0.012" rgba="0.75 0.6 0.2 1"/>
                <geom name="outer_side_e" type="box" size="0.004 0.01 0.07" pos="0.07 0 0" rgba="0.75 0.6 0.2 1"/>
                <geom name="outer_side_w" type="box" size="0.004 0.01 0.07" pos="-0.07 0 0" rgba="0.75 0.6 0.2 1"/>
                <geom name="outer_bar_top" type="box" size="0.074 0.01 0.004" pos="0 0 0.07" rgba="0.75 0.6 0.2 1"/>
                <geom name="outer_bar_bottom" type="box" size="0.074 0.01 0.004" pos="0 0 -0.07" rgba="0.75 0.6 0.2 1"/>

                <!-- Housing (inner gimbal): axis = starboard (x); 1.2 kg, 3e-3 / 2e-3 / 3e-3 kg·m² (header). -->
                <body name="housing" pos="0 0 0">
                  <joint name="inner" type="hinge" axis="1 0 0" damping="1e-3"/>
                  <inertial pos="0 0 0" mass="1.2" diaginertia="3e-3 2e-3 3e-3"/>
                  <!-- Ideal sensor: accelerometer at the gimbal centre, in the housing frame. -->
                  <site name="accel_site" pos="0 0 0" size="0.004" rgba="0 1 1 1"/>
                  <geom name="housing_case" type="cylinder" fromto="0 -0.03 0 0 0.03 0" size="0.045" rgba="0.35 0.45 0.6 0.35"/>
                  <geom name="housing_trunnion_e" type="cylinder" fromto="0.045 0 0 0.066 0 0" size="0.006" rgba="0.35 0.45 0.6 1"/>
                  <geom name="housing_trunnion_w" type="cylinder" fromto="-0.066 0 0 -0.045 0 0" size="0.006" rgba="0.35 0.45 0.6 1"/>

                  <!-- Rotor: 0.5 kg steel disc, r = 35 mm: J = 3.0625e-4 kg·m², H = 0.7656 N·m·s at 2500 rad/s (header). -->
                  <body name="rotor" pos="0 0 0">
                    <joint name="spin" type="hinge" axis="0 1 0" damping="0"/>
                    <inertial pos="0 0 0" mass="0.5" diaginertia="1.698e-4 3.0625e-4 1.698e-4"/>
                    <geom name="rotor_disc" type="cylinder" fromto="0 -0.01 0 0 0.01 0" size="0.035" rgba="0.85 0.7 0.3 1"/>
                    <geom name="rotor_mark" type="box" size="0.003 0.0085 0.019" pos="0 0 0" rgba="0.2 0.1 0.05 1"/>
                  </body>

                  <!-- Pendulum (horizon sensor): a 1 g bob on a 2.5 mm arm hanging from the
                       gimbal centre, hinged parallel to the inner axis, so it swings in the
                       North–Up plane of H. Its joint angle (axis −x) is the reading
                       s = tilt of H above the apparent horizontal. ω_p = √(m·g·l/I) = 60.7 rad/s
                       (10 Hz, a fast liquid-damped pendulum); damping 5.65e-7 N·m·s/rad gives
                       ζ = 0.7. The pivot is on the gimbal centre, so its weight makes no torque
                       about the gimbal axes; its damping reaction is < 1e-9 N·m. -->
                  <body name="pendulum" pos="0 0 0">
                    <joint name="pendulum" type="hinge" axis="-1 0 0" damping="5.65e-7"/>
                    <inertial pos="0 0 -0.0025" mass="0.001" diaginertia="4e-10 4e-10 4e-10"/>
                    <geom name="pendulum_arm" type="capsule" fromto="0 0 0 0 0 -0.035" size="0.0015" rgba="0.9 0.9 0.9 1"/>
                    <geom name="pendulum_bob" type="sphere" pos="0 0 -0.035" size="0.005" rgba="0.9 0.2 0.2 1"/>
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
    <!-- Deck drive: torque = gear·ctrl = armature·(q̈_desired + PD(error)); the rig writes the
         bracket every step. -->
    <motor name="drive_east" joint="east" class="deck_drive"/>
    <motor name="drive_north" joint="north" class="deck_drive"/>
    <motor name="drive_up" joint="up" class="deck_drive"/>
    <motor name="drive_yaw" joint="yaw" class="deck_drive"/>
    <motor name="drive_pitch" joint="pitch" class="deck_drive"/>
    <motor name="drive_roll" joint="roll" class="deck_drive"/>
    <!-- Spin motor: velocity servo holding Ω, kv = 3.0625e-2 N·m·s/rad (J/kv = 10 ms). -->
    <velocity name="spin_motor" joint="spin" kv="3.0625e-2"/>
    <!-- Horizontal-correction torque motor on the outer gimbal axis (N·m). -->
    <motor name="correction_motor" joint="outer" gear="1"/>
    <!-- Latitude-compensation torque motor on the inner gimbal axis (N·m). -->
    <motor name="latitude_motor" joint="inner" gear="1"/>
  </actuator>

  <sensor>
    <accelerometer name="accel" site="accel_site"/>
    <jointpos name="pendulum_angle" joint="pendulum"/>
    <jointpos name="outer_angle" joint="outer"/>
    <jointpos name="inner_angle" joint="inner"/>
  </sensor>
</mujoco>
