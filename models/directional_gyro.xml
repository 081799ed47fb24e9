<!--
  gyro-rig: directional gyroscope (DG) with horizontal correction on a rolling deck.

  Frames. MuJoCo's world is inertial; at t = 0 it coincides with the local level frame,
  ENU: x East, y North, z Up. The rig drives the deck chain below exactly along a prescribed
  trajectory (docs/physics.md#exact-deck-motion): every deck joint has a very large armature (1e10) and is driven by a
  feed-forward motor torque armature·q̈_desired plus a small PD term, so the gyro's reactions
  cannot move the deck and every child body feels the true accelerations (a mocap body would
  not: mocap bodies carry no velocity).

  Chain: world → vehicle (slides: East, North, Up, at the rolling centre)
               → heading (hinge about −Up: positive = clockwise, like a heading)
               → pitch_frame (hinge about the ship's starboard axis: positive = bow up)
               → deck (hinge about the bow axis: positive = starboard down)
               → instrument (fixed, `offset_m` above the rolling centre along the deck normal;
                             the rig sets body_pos from the scenario)
               → outer_gimbal (hinge "outer" about the deck normal; the correction motor)
               → housing     (hinge "inner" about the starboard axis ⟂ outer axis and rotor)
               → rotor       (hinge "spin" about the bow axis: H = J·Ω points North)
               + pendulum    (hinge "pendulum" on the housing, parallel to the inner axis)

  The outer gimbal, housing and rotor have their centres of mass on the gimbal centre; the
  pendulum bob does not (it hangs l below it), so about the spin axis the housing carries the
  bob's pendulosity m·l·(g + z_c·σ²), and the roll swings housing and rotor about H. These
  torques, passed through the Cardan geometry, tilt a free gyro at a constant rate (gimbal
  rectification, docs/physics.md#gimbal-rectification). Contacts are off.
  Units: SI (m, kg, s, rad). Every inertial below is explicit; geoms are for display only.
-->
<mujoco model="directional_gyro">
  <compiler angle="radian" autolimits="true"/>

  <!-- RK4 at dt = 2 ms: ω_n·dt = 0.25 for the 125 rad/s nutation (RK4's amplitude error per
       step ≈ (ω_n·dt)^6/144 = 1.7e-6, far below the bearing damping); the rig overrides
       timestep and integrator from the scenario. Contacts and the constraint solver are not
       needed (no contacts, no limits, no equality constraints): disabling them lowers the
       cost of a step. Gravity: g = 9.81 m/s² (the paper's value). -->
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

              <!-- Outer gimbal: axis = deck normal. Mass 0.2 kg, inertia about its axis 2e-4
                   kg·m² (a 0.14 m aluminium ring frame). Bearing damping 2e-4 N·m·s/rad: viscous
                   friction of a precision ball-bearing pair with pick-offs; it is what keeps the
                   nutation stable under positional correction (docs/physics.md#nutation-and-bearing-damping: without it the
                   nutation pair grows at +ε/2). -->
              <body name="outer_gimbal" pos="0 0 0">
                <joint name="outer" type="hinge" axis="0 0 1" damping="2e-4"/>
                <inertial pos="0 0 0" mass="0.2" diaginertia="2e-4 2e-4 2e-4"/>
                <geom name="outer_ring_top" type="cylinder" fromto="0 0 0.065 0 0 0.075" size="0.012" rgba="0.75 0.6 0.2 1"/>
                <geom name="outer_ring_bottom" type="cylinder" fromto="0 0 -0.075 0 0 -0.065" size="0.012" rgba="0.75 0.6 0.2 1"/>
                <geom name="outer_side_e" type="box" size="0.004 0.01 0.07" pos="0.07 0 0" rgba="0.75 0.6 0.2 1"/>
                <geom name="outer_side_w" type="box" size="0.004 0.01 0.07" pos="-0.07 0 0" rgba="0.75 0.6 0.2 1"/>
                <geom name="outer_bar_top" type="box" size="0.074 0.01 0.004" pos="0 0 0.07" rgba="0.75 0.6 0.2 1"/>
                <geom name="outer_bar_bottom" type="box" size="0.074 0.01 0.004" pos="0 0 -0.07" rgba="0.75 0.6 0.2 1"/>

                <!-- Housing (inner gimbal): axis = starboard (x), ⟂ outer axis and rotor.
                     Mass 0.15 kg, inertia 3e-4 kg·m² about the inner and outer axes. With the
                     rotor this gives I_inner = 3.12e-4, I_outer = 5.12e-4 kg·m² and a nutation
                     frequency ω_n = H/√(I_inner·I_outer) = 125 rad/s, 125× the paper's rolling
                     frequency (≥ 50× required). Bearing damping as the outer axis. -->
                <body name="housing" pos="0 0 0">
                  <joint name="inner" type="hinge" axis="1 0 0" damping="2e-4"/>
                  <inertial pos="0 0 0" mass="0.15" diaginertia="3e-4 2e-4 3e-4"/>
                  <!-- Ideal sensor: accelerometer at the gimbal centre, in the housing frame. -->
                  <site name="accel_site" pos="0 0 0" size="0.004" rgba="0 1 1 1"/>
                  <geom name="housing_case" type="cylinder" fromto="0 -0.03 0 0 0.03 0" size="0.045" rgba="0.35 0.45 0.6 0.35"/>
                  <geom name="housing_trunnion_e" type="cylinder" fromto="0.045 0 0 0.066 0 0" size="0.006" rgba="0.35 0.45 0.6 1"/>
                  <geom name="housing_trunnion_w" type="cylinder" fromto="-0.066 0 0 -0.045 0 0" size="0.006" rgba="0.35 0.45 0.6 1"/>

                  <!-- Rotor: brass disc, mass 0.10 kg, radius 20 mm, 16 mm thick:
                       J = ½·m·r² = 2.0e-5 kg·m² about the spin axis, 1.2e-5 transverse.
                       Spin 2500 rad/s (23 900 rpm, a typical aviation DG) gives
                       H = J·Ω = 0.05 N·m·s. Axisymmetric, so its spin angle does not enter
                       the dynamics. -->
                  <body name="rotor" pos="0 0 0">
                    <joint name="spin" type="hinge" axis="0 1 0" damping="0"/>
                    <inertial pos="0 0 0" mass="0.10" diaginertia="1.2e-5 2.0e-5 1.2e-5"/>
                    <geom name="rotor_disc" type="cylinder" fromto="0 -0.008 0 0 0.008 0" size="0.02" rgba="0.85 0.7 0.3 1"/>
                    <geom name="rotor_mark" type="box" size="0.003 0.0085 0.019" pos="0 0 0" rgba="0.2 0.1 0.05 1"/>
                  </body>

                  <!-- Pendulum (horizon sensor): a 1 g bob on a 2.5 mm arm hanging from the
                       gimbal centre, hinged parallel to the inner axis, so it swings in the
                       North–Up plane of H. Its joint angle (axis −x) is the reading
                       s = tilt of H above the apparent horizontal. ω_p = √(m·g·l/I) = 60.7 rad/s
                       (10 Hz, a fast liquid-damped pendulum); damping 5.65e-7 N·m·s/rad gives
                       ζ = 0.7. The pivot is on the gimbal centre, but the bob hangs below it:
                       rolled about H its weight and the deck's acceleration make a torque
                       about the spin axis (pendulosity m·l·(g + z_c σ²), part of the gimbal
                       rectification); its damping reaction is < 1e-9 N·m. -->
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
    <!-- Spin motor: a velocity servo holding Ω (ctrl = Ω in rad/s); kv = 2e-3 N·m·s/rad gives a
         time constant J/kv = 10 ms, quick enough to hold Ω against the deck's roll. -->
    <velocity name="spin_motor" joint="spin" kv="2e-3"/>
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
