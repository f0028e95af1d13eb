<!-- seqsync example scene "lid_placing": two compact 6-DOF arms on pedestals at either side of a
     table carry a square lid together from a stand to an open container and put it on.
     World frame: x to the right (from the left arm to the right arm), y away from the viewer, z up;
     metres, radians. The scene file (scene.json) names the joints, sites, geoms and bodies used here.

     Contacts: only the lid collides (contype 1). The table, stand, container, floor and the two
     palms have contype 0 / conaffinity 1: they touch the lid and nothing else; arm links never
     collide. All collision geoms are boxes (MuJoCo's box-box collider gives a flat resting contact;
     cylinder contacts go through the general convex collider, a single point, and wobble).

     Each arm: base yaw (j1, z), shoulder pitch (j2), elbow pitch (j3), forearm roll (j4), wrist pitch
     (j5), hand roll (j6); the pitch axes are world y at j1 = 0. The hand is a flat palm at the end of
     a short stub; the hand site is the palm's centre. Position servos (gain kp, bias -kp q) drive
     every joint; seqsync compensates the arms' gravity. -->
<mujoco model="seqsync_lid_placing">
  <compiler angle="radian"/>
  <option timestep="0.002" gravity="0 0 -9.81" cone="elliptic" impratio="5" integrator="Euler"/>

  <default>
    <joint damping="20" armature="0.1" limited="true"/>
    <geom contype="0" conaffinity="0" group="1" rgba="0.55 0.6 0.7 1"/>
    <default class="env">
      <geom contype="0" conaffinity="1" group="0" friction="0.8 0.005 0.0001" rgba="0.6 0.45 0.3 1"/>
    </default>
    <default class="wrist">
      <joint damping="2" armature="0.02"/>
    </default>
    <default class="palm">
      <geom contype="0" conaffinity="1" group="0" friction="0.9 0.005 0.0001" rgba="0.15 0.15 0.2 1"/>
    </default>
    <default class="servo_big">
      <general gainprm="400" biastype="affine" biasprm="0 -400 0" ctrllimited="false" forcelimited="true" forcerange="-120 120"/>
    </default>
    <default class="servo_small">
      <general gainprm="60" biastype="affine" biasprm="0 -60 0" ctrllimited="false" forcelimited="true" forcerange="-25 25"/>
    </default>
  </default>

  <worldbody>
    <light pos="0 0.2 3" dir="0 0 -1"/>
    <light pos="0 -1.5 2" dir="0 0.6 -0.8" diffuse="0.3 0.3 0.3"/>
    <geom name="floor" type="plane" size="3 3 0.1" class="env" friction="1 0.005 0.0001" rgba="0.85 0.85 0.85 1"/>

    <!-- Table: top at z = 0.75, x in [-0.30, 0.30], y in [-0.14, 0.46]. -->
    <geom name="table" type="box" pos="0 0.16 0.725" size="0.30 0.30 0.025" class="env"/>
    <geom type="box" pos="0 0.16 0.35" size="0.04 0.04 0.35" rgba="0.45 0.3 0.2 1"/>

    <!-- Stand the lid starts on: top at z = 0.90, 10 x 10 cm, at (0, 0). -->
    <geom name="stand" type="box" pos="0 0 0.825" size="0.05 0.05 0.075" class="env" rgba="0.5 0.5 0.55 1"/>

    <!-- Open container: 20 x 20 cm outside, walls 1 cm, rim at z = 0.87, centred at (0, 0.32). -->
    <geom name="pot_bottom" type="box" pos="0 0.32 0.755" size="0.10 0.10 0.005" class="env" rgba="0.3 0.45 0.6 1"/>
    <geom name="pot_left" type="box" pos="-0.09 0.32 0.81" size="0.01 0.10 0.06" class="env" rgba="0.3 0.45 0.6 1"/>
    <geom name="pot_right" type="box" pos="0.09 0.32 0.81" size="0.01 0.10 0.06" class="env" rgba="0.3 0.45 0.6 1"/>
    <geom name="pot_front" type="box" pos="0 0.23 0.81" size="0.08 0.01 0.06" class="env" rgba="0.3 0.45 0.6 1"/>
    <geom name="pot_back" type="box" pos="0 0.41 0.81" size="0.08 0.01 0.06" class="env" rgba="0.3 0.45 0.6 1"/>

    <!-- The lid: 30 x 24 x 2 cm, 0.3 kg, with a knob (visual only), resting on the stand. -->
    <body name="lid" pos="0 0 0.91">
      <freejoint name="lid"/>
      <geom name="lid" type="box" size="0.15 0.12 0.01" mass="0.3" contype="1" conaffinity="1" group="0"
            friction="0.8 0.005 0.0001" rgba="0.85 0.55 0.2 1"/>
      <geom type="cylinder" pos="0 0 0.02" size="0.02 0.01" mass="0.02" rgba="0.3 0.2 0.1 1"/>
    </body>

    <!-- Left arm: pedestal at x = -0.62; at home the hand points along +x, palm up. -->
    <geom type="cylinder" pos="-0.62 0.16 0.35" size="0.06 0.35" rgba="0.3 0.3 0.32 1"/>
    <body name="left_base" pos="-0.62 0.16 0.70">
      <geom type="cylinder" size="0.07 0.03" rgba="0.25 0.25 0.3 1"/>
      <body name="left_link1" pos="0 0 0.03">
        <joint name="left_j1" axis="0 0 1" range="-2.5 2.5"/>
        <inertial pos="0 0 0.04" mass="2" diaginertia="0.01 0.01 0.005"/>
        <geom type="cylinder" pos="0 0 0.035" size="0.05 0.035"/>
        <body name="left_link2" pos="0 0 0.07">
          <joint name="left_j2" axis="0 1 0" range="-2.0 2.0"/>
          <inertial pos="0 0 0.16" mass="1.5" diaginertia="0.015 0.015 0.002"/>
          <geom type="capsule" fromto="0 0 0 0 0 0.32" size="0.035"/>
          <body name="left_link3" pos="0 0 0.32">
            <joint name="left_j3" axis="0 1 0" range="-2.7 2.7"/>
            <inertial pos="0 0 0.15" mass="1.0" diaginertia="0.009 0.009 0.001"/>
            <geom type="capsule" fromto="0 0 0 0 0 0.30" size="0.03"/>
            <body name="left_link4" pos="0 0 0.30">
              <joint name="left_j4" class="wrist" axis="0 0 1" range="-2.8 2.8"/>
              <inertial pos="0 0 0" mass="0.25" diaginertia="0.0005 0.0005 0.0005"/>
              <body name="left_link5">
                <joint name="left_j5" class="wrist" axis="0 1 0" range="-2.2 2.2"/>
                <inertial pos="0 0 0" mass="0.25" diaginertia="0.0005 0.0005 0.0005"/>
                <geom type="sphere" size="0.035"/>
                <body name="left_hand">
                  <joint name="left_j6" class="wrist" axis="0 0 1" range="-2.8 2.8"/>
                  <inertial pos="0 0 0.07" mass="0.3" diaginertia="0.0008 0.0008 0.0008"/>
                  <geom type="capsule" fromto="0 0 0 0 0 0.07" size="0.015"/>
                  <!-- Hand frame at home: x = world down, y = world y, z = world +x. -->
                  <geom name="left_palm" type="box" class="palm" pos="0 0 0.10" size="0.005 0.03 0.03"/>
                  <site name="left_hand" pos="0 0 0.10" size="0.01"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>

    <!-- Right arm: the mirror image at x = +0.62; at home the hand points along -x, palm up. -->
    <geom type="cylinder" pos="0.62 0.16 0.35" size="0.06 0.35" rgba="0.3 0.3 0.32 1"/>
    <body name="right_base" pos="0.62 0.16 0.70">
      <geom type="cylinder" size="0.07 0.03" rgba="0.25 0.25 0.3 1"/>
      <body name="right_link1" pos="0 0 0.03">
        <joint name="right_j1" axis="0 0 1" range="-2.5 2.5"/>
        <inertial pos="0 0 0.04" mass="2" diaginertia="0.01 0.01 0.005"/>
        <geom type="cylinder" pos="0 0 0.035" size="0.05 0.035"/>
        <body name="right_link2" pos="0 0 0.07">
          <joint name="right_j2" axis="0 1 0" range="-2.0 2.0"/>
          <inertial pos="0 0 0.16" mass="1.5" diaginertia="0.015 0.015 0.002"/>
          <geom type="capsule" fromto="0 0 0 0 0 0.32" size="0.035"/>
          <body name="right_link3" pos="0 0 0.32">
            <joint name="right_j3" axis="0 1 0" range="-2.7 2.7"/>
            <inertial pos="0 0 0.15" mass="1.0" diaginertia="0.009 0.009 0.001"/>
            <geom type="capsule" fromto="0 0 0 0 0 0.30" size="0.03"/>
            <body name="right_link4" pos="0 0 0.30">
              <joint name="right_j4" class="wrist" axis="0 0 1" range="-2.8 2.8"/>
              <inertial pos="0 0 0" mass="0.25" diaginertia="0.0005 0.0005 0.0005"/>
              <body name="right_link5">
                <joint name="right_j5" class="wrist" axis="0 1 0" range="-2.2 2.2"/>
                <inertial pos="0 0 0" mass="0.25" diaginertia="0.0005 0.0005 0.0005"/>
                <geom type="sphere" size="0.035"/>
                <body name="right_hand">
                  <joint name="right_j6" class="wrist" axis="0 0 1" range="-2.8 2.8"/>
                  <inertial pos="0 0 0.07" mass="0.3" diaginertia="0.0008 0.0008 0.0008"/>
                  <geom type="capsule" fromto="0 0 0 0 0 0.07" size="0.015"/>
                  <!-- Hand frame at home: x = world up, y = world y, z = world -x. -->
                  <geom name="right_palm" type="box" class="palm" pos="0 0 0.10" size="0.005 0.03 0.03"/>
                  <site name="right_hand" pos="0 0 0.10" size="0.01"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <general name="left_j1" joint="left_j1" class="servo_big"/>
    <general name="left_j2" joint="left_j2" class="servo_big"/>
    <general name="left_j3" joint="left_j3" class="servo_big"/>
    <general name="left_j4" joint="left_j4" class="servo_small"/>
    <general name="left_j5" joint="left_j5" class="servo_small"/>
    <general name="left_j6" joint="left_j6" class="servo_small"/>
    <general name="right_j1" joint="right_j1" class="servo_big"/>
    <general name="right_j2" joint="right_j2" class="servo_big"/>
    <general name="right_j3" joint="right_j3" class="servo_big"/>
    <general name="right_j4" joint="right_j4" class="servo_small"/>
    <general name="right_j5" joint="right_j5" class="servo_small"/>
    <general name="right_j6" joint="right_j6" class="servo_small"/>
  </actuator>
</mujoco>
