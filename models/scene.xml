<!--
  The rig in a scene for MuJoCo's own viewer: floor, lights, sky and a camera around
  directional_gyro.xml (the model itself is unchanged and included whole).

    python -m mujoco.viewer --mjcf models/scene.xml      (pip install mujoco==3.17.0)
    rig run --set sim.model_path=models/scene.xml

  The floor is for the eye only: contype = conaffinity = 0 (and contacts are disabled in the
  model's options), so it never touches the deck or the instrument, and the rig's results
  on this file are those of directional_gyro.xml. It lies 1.5 m below the rolling centre,
  clear of the deck plate (half-length 3 m) for pitch and roll up to 30° (3 m · sin 30° = 1.5 m)
  and of moderate heave.
-->
<mujoco model="directional_gyro scene">
  <include file="directional_gyro.xml"/>

  <!-- Where the free camera looks at start-up: the gimbal, 2 m above the rolling centre. -->
  <statistic center="0 0 1.6" extent="2.5"/>

  <visual>
    <headlight diffuse="0.6 0.6 0.6" ambient="0.3 0.3 0.3" specular="0 0 0"/>
    <rgba haze="0.15 0.25 0.35 1"/>
    <global azimuth="135" elevation="-20"/>
  </visual>

  <asset>
    <texture name="skybox" type="skybox" builtin="gradient" rgb1="0.3 0.5 0.7" rgb2="0 0 0"
             width="512" height="3072"/>
    <texture name="groundplane" type="2d" builtin="checker" mark="edge" rgb1="0.2 0.3 0.4"
             rgb2="0.1 0.2 0.3" markrgb="0.8 0.8 0.8" width="300" height="300"/>
    <material name="groundplane" texture="groundplane" texuniform="true" texrepeat="5 5"
              reflectance="0.2"/>
  </asset>

  <worldbody>
    <light name="top" pos="0 0 6" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" pos="0 0 -1.5" size="0 0 0.05" material="groundplane"
          contype="0" conaffinity="0"/>
    <!-- From the port quarter, looking at the instrument on its mast. -->
    <camera name="overview" mode="fixed" pos="-3.2 -3.2 3.2" xyaxes="0.707 -0.707 0 0.33 0.33 0.88"/>
    <!-- Close up on the gimbal. -->
    <camera name="gimbal" mode="fixed" pos="-0.35 -0.35 2.25" xyaxes="0.707 -0.707 0 0.3 0.3 0.9"/>
  </worldbody>
</mujoco>
