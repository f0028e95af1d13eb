<!-- seqsync scene "tray": two 6-DOF arms on pedestals at either side of a narrow table carry a
     serving tray with a loose ball on it: they slide their flat palms under the tray's ends, lift it,
     carry it 0.30 m along the table and set it down again.
     World frame: x to the right (from the left arm to the right arm), y along the table (the carry
     direction), z up; metres, radians. The scene file (tray.json) names the joints, sites, geoms and
     bodies used here.

     The tray: a rimless 46 x 32 cm board, 1.2 cm thick, 0.6 kg (a melamine serving tray of this
     size weighs 0.5-0.7 kg), with an anti-slip rubber top (a 2 mm mat over the whole top, friction
     0.9). The board's underside (melamine) has friction 0.5. The table is 26 cm wide, so the tray's
     ends stick out 10 cm on either side and the palms can go under them, as under a tray's
     handles.

     The ball: a tennis ball (radius 3.35 cm, 57 g) lying on the tray's centre. It rolls: its
     contacts have condim 6 (sliding, torsional and rolling friction). Rolling resistance 0.002 m
     (MuJoCo's rolling friction, a torque per unit normal force) is a rolling-resistance coefficient
     of 0.002 / 0.0335 = 0.06, that of a felt ball on a rubber mat (a hard ball on a hard tray is
     0.001-0.005). So the ball stays put while the tray is tilted less than atan(0.06) = 3.4 degrees
     (2.3 cm of height difference between the palms, 0.39 m apart) and accelerated less than
     0.06 g = 0.59 m/s^2; beyond that it starts to roll, and there is no rim to stop it. MuJoCo uses
     the larger of two geoms' friction coefficients, so the ball's coefficients are those of its
     contacts with the mat.

     The hands: flat palms (7 x 10 cm, rubber pads, friction 1.0) that support the tray from
     below; there are no fingers and no gripper: friction carries the tray when it is moved
     sideways, gravity keeps it on the palms. Each palm holds its orientation (the IK's hand axes),
     so a tray tilted by unequal palm heights rests on a palm's edge.

     Contacts: only the tray and the ball collide (contype 1). The table, floor and the palms have
     contype 0 / conaffinity 1: they touch the tray and the ball and nothing else; arm links never
     collide.

     Each arm (the arms of examples/lid_placing): base yaw (j1, z), shoulder pitch (j2), elbow pitch
     (j3), forearm roll (j4), wrist pitch (j5), hand roll (j6); the pitch axes are world y at j1 = 0.
     The hand site is the palm's centre. Position servos (gain kp, bias -kp q) drive every joint;
     seqsync compensates the arms' gravity, not the tray's weight. -->
<mujoco model="seqsync_tray">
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
      <geom contype="0" conaffinity="1" group="0" friction="1.0 0.005 0.0001" rgba="0.15 0.15 0.2 1"/>
    </default>
    <default class="servo_big">
      <general gainprm="400" biastype="affine" biasprm="0 -400 0" ctrllimited="false" forcelimited="true" forcerange="-120 120"/>
    </default>
    <default class="servo_small">
      <general gainprm="60" biastype="affine" biasprm="0 -60 0" ctrllimited="false" forcelimited="true" forcerange="-25 25"/>
    </default>
  </default>

  <worldbody>
    <light pos="0 0.15 3" dir="0 0 -1"/>
    <light pos="0 -1.5 2" dir="0 0.6 -0.8" diffuse="0.3 0.3 0.3"/>
    <geom name="floor" type="plane" size="3 3 0.1" class="env" friction="1 0.005 0.0001" rgba="0.85 0.85 0.85 1"/>

    <!-- Table: top at z = 0.75, x in [-0.13, 0.13], y in [-0.25, 0.55] (a narrow sideboard). -->
    <geom name="table" type="box" pos="0 0.15 0.725" size="0.13 0.40 0.025" class="env"/>
    <geom type="box" pos="0 0.15 0.35" size="0.04 0.04 0.35" rgba="0.45 0.3 0.2 1"/>

    <!-- The tray: board 0.46 x 0.32 x 0.01 m (0.58 kg) with a 2 mm rubber mat on top (0.02 kg),
         resting on the table at (0, 0): bottom at z = 0.75, top at z = 0.762. -->
    <body name="tray" pos="0 0 0.755">
      <freejoint name="tray"/>
      <geom name="tray" type="box" size="0.23 0.16 0.005" mass="0.58" contype="1" conaffinity="1" group="0"
            friction="0.5 0.005 0.0001" rgba="0.85 0.85 0.8 1"/>
      <geom name="tray_mat" type="box" pos="0 0 0.006" size="0.23 0.16 0.001" mass="0.02" contype="1" conaffinity="1"
            group="0" friction="0.9 0.005 0.0001" rgba="0.25 0.3 0.35 1"/>
    </body>

    <!-- The ball: a tennis ball, radius 0.0335 m, 57 g, on the tray's centre. -->
    <body name="ball" pos="0 0 0.7955">
      <freejoint name="ball"/>
      <geom name="ball" type="sphere" size="0.0335" mass="0.057" contype="1" conaffinity="1" group="0" condim="6"
            friction="0.9 0.005 0.002" rgba="0.8 0.9 0.2 1"/>
    </body>

    <!-- Left arm: pedestal at x = -0.60, y = 0.15 (halfway along the carry); at home the hand points
         along +x, palm up. -->
    <geom type="cylinder" pos="-0.60 0.15 0.35" size="0.06 0.35" rgba="0.3 0.3 0.32 1"/>
    <body name="left_base" pos="-0.60 0.15 0.70">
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
                  <geom name="left_palm" type="box" class="palm" pos="0 0 0.10" size="0.005 0.05 0.035"/>
                  <site name="left_hand" pos="0 0 0.10" size="0.01"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>

    <!-- Right arm: the mirror image at x = +0.60; at home the hand points along -x, palm up. -->
    <geom type="cylinder" pos="0.60 0.15 0.35" size="0.06 0.35" rgba="0.3 0.3 0.32 1"/>
    <body name="right_base" pos="0.60 0.15 0.70">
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
                  <geom name="right_palm" type="box" class="palm" pos="0 0 0.10" size="0.005 0.05 0.035"/>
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
