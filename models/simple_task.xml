<!-- seqsync simple-task scene (thesis 5.1): the upper body of a small humanoid like ROBOTIS-OP2,
     sitting, with two arms of three joints each (shoulder pitch, shoulder roll, elbow).
     World frame: x forward, y to the robot's left, z up; metres. Nothing collides: the task only
     moves the hands (thesis: "contact with an object is not taken into account").
     The code (src/sim/scene.cpp) expects the names used here; it validates them after loading. -->
<mujoco model="seqsync_simple_task">
  <compiler angle="radian"/>
  <option timestep="0.002" gravity="0 0 -9.81" integrator="Euler"/>

  <default>
    <joint damping="1.0" armature="0.01" limited="true"/>
    <geom contype="0" conaffinity="0" rgba="0.75 0.75 0.8 1"/>
    <general gainprm="20" biastype="affine" biasprm="0 -20 0" ctrllimited="false" forcelimited="true" forcerange="-5 5"/>
  </default>

  <worldbody>
    <light pos="0 0 2" dir="0 0 -1"/>
    <geom name="floor" type="plane" size="1 1 0.1" rgba="0.85 0.85 0.85 1"/>
    <!-- Static torso and head (the robot sits; only the arms move). -->
    <geom name="pelvis" type="box" pos="0 0 0.16" size="0.05 0.06 0.04"/>
    <geom name="torso" type="box" pos="0 0 0.31" size="0.045 0.065 0.11"/>
    <geom name="neck" type="capsule" fromto="0 0 0.42 0 0 0.46" size="0.015"/>
    <geom name="head" type="sphere" pos="0.01 0 0.50" size="0.05" rgba="0.3 0.3 0.35 1"/>

    <body name="left_upper_arm" pos="0 0.085 0.40">
      <joint name="left_shoulder_pitch" axis="0 1 0" range="-3.4 1.0"/>
      <joint name="left_shoulder_roll" axis="1 0 0" range="-0.7 2.6"/>
      <inertial pos="0 0 -0.06" mass="0.15" diaginertia="0.0002 0.0002 0.00002"/>
      <geom type="capsule" fromto="0 0 0 0 0 -0.12" size="0.016"/>
      <body name="left_forearm" pos="0 0 -0.12">
        <joint name="left_elbow" axis="0 1 0" range="-2.6 0.05"/>
        <inertial pos="0 0 -0.065" mass="0.1" diaginertia="0.00015 0.00015 0.00001"/>
        <geom type="capsule" fromto="0 0 0 0 0 -0.13" size="0.014"/>
        <site name="left_hand" pos="0 0 -0.13" size="0.012"/>
      </body>
    </body>

    <body name="right_upper_arm" pos="0 -0.085 0.40">
      <joint name="right_shoulder_pitch" axis="0 1 0" range="-3.4 1.0"/>
      <joint name="right_shoulder_roll" axis="1 0 0" range="-2.6 0.7"/>
      <inertial pos="0 0 -0.06" mass="0.15" diaginertia="0.0002 0.0002 0.00002"/>
      <geom type="capsule" fromto="0 0 0 0 0 -0.12" size="0.016"/>
      <body name="right_forearm" pos="0 0 -0.12">
        <joint name="right_elbow" axis="0 1 0" range="-2.6 0.05"/>
        <inertial pos="0 0 -0.065" mass="0.1" diaginertia="0.00015 0.00015 0.00001"/>
        <geom type="capsule" fromto="0 0 0 0 0 -0.13" size="0.014"/>
        <site name="right_hand" pos="0 0 -0.13" size="0.012"/>
      </body>
    </body>
  </worldbody>

  <actuator>
    <general name="left_shoulder_pitch" joint="left_shoulder_pitch"/>
    <general name="left_shoulder_roll" joint="left_shoulder_roll"/>
    <general name="left_elbow" joint="left_elbow"/>
    <general name="right_shoulder_pitch" joint="right_shoulder_pitch"/>
    <general name="right_shoulder_roll" joint="right_shoulder_roll"/>
    <general name="right_elbow" joint="right_elbow"/>
  </actuator>
</mujoco>
