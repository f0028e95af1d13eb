<!-- seqsync box-picking scene (thesis 5.2): a WAM-like arm (left, front) and a SCHUNK-like arm
     (right, back) at a table with a box; an open drawer to the left (-x).
     World frame: x to the right (towards the schunk side), y away from the wam, z up; metres.
     The code (src/sim/scene.cpp) expects the names used here; it validates them after loading.

     Contacts: only the box collides (contype 1). The table, floor, drawer and the hand plates have
     contype 0 / conaffinity 1, so they touch the box and nothing else; arm links never collide.
     The wam paddle has high friction (it holds the box); the schunk fence has low friction (it is
     a stop), so the grasp works like a hand pressing the box against the far hand's palm and fence. -->
<mujoco model="seqsync_box_picking">
  <compiler angle="radian"/>
  <option timestep="0.002" gravity="0 0 -9.81" cone="elliptic" impratio="5" integrator="Euler"/>

  <default>
    <joint damping="30" armature="0.1" limited="true"/>
    <geom contype="0" conaffinity="0" group="1" rgba="0.7 0.7 0.75 1"/>
    <default class="env">
      <geom contype="0" conaffinity="1" group="0" friction="0.8 0.005 0.0001" rgba="0.55 0.4 0.25 1"/>
    </default>
    <default class="wrist">
      <joint damping="3" armature="0.02"/>
    </default>
    <default class="hand">
      <geom contype="0" conaffinity="1" group="0" rgba="0.2 0.2 0.25 1"/>
    </default>
    <default class="servo_big">
      <general gainprm="600" biastype="affine" biasprm="0 -600 0" ctrllimited="false" forcelimited="true" forcerange="-150 150"/>
    </default>
    <default class="servo_small">
      <general gainprm="80" biastype="affine" biasprm="0 -80 0" ctrllimited="false" forcelimited="true" forcerange="-30 30"/>
    </default>
  </default>

  <worldbody>
    <light pos="0 0 3" dir="0 0 -1"/>
    <geom name="floor" type="plane" size="3 3 0.1" class="env" friction="1 0.005 0.0001" rgba="0.85 0.85 0.85 1"/>

    <!-- Table: top at z = 0.75, x in [-0.25, 0.25], y in [-0.25, 0.20]. Low friction so the box slides. -->
    <geom name="table" type="box" pos="0 -0.025 0.725" size="0.25 0.225 0.025" class="env" friction="0.3 0.005 0.0001"/>
    <geom type="box" pos="0 -0.025 0.35" size="0.03 0.03 0.35" rgba="0.45 0.3 0.2 1"/>

    <!-- Open drawer to the left: inner x in [-0.75, -0.35], y in [-0.05, 0.39], bottom at z = 0.40. -->
    <geom name="drawer_bottom" type="box" pos="-0.55 0.17 0.39" size="0.22 0.24 0.01" class="env" rgba="0.4 0.45 0.6 1"/>
    <geom name="drawer_left" type="box" pos="-0.76 0.17 0.49" size="0.01 0.24 0.09" class="env" rgba="0.4 0.45 0.6 1"/>
    <geom name="drawer_right" type="box" pos="-0.34 0.17 0.49" size="0.01 0.24 0.09" class="env" rgba="0.4 0.45 0.6 1"/>
    <geom name="drawer_front" type="box" pos="-0.55 -0.06 0.49" size="0.22 0.01 0.09" class="env" rgba="0.4 0.45 0.6 1"/>
    <geom name="drawer_back" type="box" pos="-0.55 0.40 0.49" size="0.22 0.01 0.09" class="env" rgba="0.4 0.45 0.6 1"/>
    <geom type="box" pos="-0.55 0.17 0.19" size="0.2 0.2 0.19" rgba="0.35 0.35 0.45 1"/>

    <!-- The box: 0.14 x 0.20 x 0.10 m, 0.4 kg, resting on the table. -->
    <body name="box" pos="0 -0.02 0.80">
      <freejoint name="box"/>
      <geom name="box" type="box" size="0.06 0.10 0.05" mass="0.4" contype="1" conaffinity="1" group="0"
            friction="0.3 0.005 0.0001" rgba="0.85 0.6 0.2 1"/>
    </body>

    <!-- wam: 6 joints (base yaw, shoulder pitch, elbow, forearm roll, wrist pitch, wrist roll) and a
         paddle hand; the hand's z axis points along +y at the home orientation. -->
    <body name="wam_base" pos="-0.2 -0.55 0.70">
      <geom type="cylinder" size="0.09 0.05" rgba="0.3 0.3 0.35 1"/>
      <body name="wam_link1" pos="0 0 0.05">
        <joint name="wam_j1" axis="0 0 1" range="-2.6 2.6"/>
        <inertial pos="0 0 0.06" mass="3" diaginertia="0.02 0.02 0.01"/>
        <geom type="cylinder" pos="0 0 0.06" size="0.06 0.06"/>
        <body name="wam_link2" pos="0 0 0.12">
          <joint name="wam_j2" axis="1 0 0" range="-2.2 2.2"/>
          <inertial pos="0 0 0.21" mass="2" diaginertia="0.03 0.03 0.004"/>
          <geom type="capsule" fromto="0 0 0 0 0 0.42" size="0.045"/>
          <body name="wam_link3" pos="0 0 0.42">
            <joint name="wam_j3" axis="1 0 0" range="-2.7 2.7"/>
            <inertial pos="0 0 0.19" mass="1.2" diaginertia="0.015 0.015 0.002"/>
            <geom type="capsule" fromto="0 0 0 0 0 0.38" size="0.035"/>
            <body name="wam_link4" pos="0 0 0.38">
              <joint name="wam_j4" class="wrist" axis="0 0 1" range="-2.8 2.8"/>
              <inertial pos="0 0 0" mass="0.3" diaginertia="0.0006 0.0006 0.0006"/>
              <body name="wam_link5">
                <joint name="wam_j5" class="wrist" axis="1 0 0" range="-2.2 2.2"/>
                <inertial pos="0 0 0" mass="0.3" diaginertia="0.0006 0.0006 0.0006"/>
                <geom type="sphere" size="0.04"/>
                <body name="wam_hand">
                  <joint name="wam_j6" class="wrist" axis="0 0 1" range="-2.8 2.8"/>
                  <inertial pos="0 0 0.07" mass="0.4" diaginertia="0.001 0.001 0.001"/>
                  <geom type="capsule" fromto="0 0 0 0 0 0.09" size="0.02"/>
                  <geom name="wam_paddle" type="box" class="hand" pos="0 0 0.095" size="0.04 0.04 0.005"
                        friction="1 0.005 0.0001"/>
                  <site name="wam_hand" pos="0 0 0.10" size="0.01"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>

    <!-- schunk: the same kinematic structure, facing -y, with an L-shaped hand: a palm that goes
         under the box's far edge and a low fence at the palm's outer end. -->
    <body name="schunk_base" pos="0 0.80 0.70">
      <geom type="cylinder" size="0.09 0.05" rgba="0.35 0.3 0.3 1"/>
      <body name="schunk_link1" pos="0 0 0.05">
        <joint name="schunk_j1" axis="0 0 1" range="-2.6 2.6"/>
        <inertial pos="0 0 0.06" mass="3" diaginertia="0.02 0.02 0.01"/>
        <geom type="cylinder" pos="0 0 0.06" size="0.06 0.06"/>
        <body name="schunk_link2" pos="0 0 0.12">
          <joint name="schunk_j2" axis="1 0 0" range="-2.2 2.2"/>
          <inertial pos="0 0 0.21" mass="2" diaginertia="0.03 0.03 0.004"/>
          <geom type="capsule" fromto="0 0 0 0 0 0.42" size="0.045"/>
          <body name="schunk_link3" pos="0 0 0.42">
            <joint name="schunk_j3" axis="1 0 0" range="-2.7 2.7"/>
            <inertial pos="0 0 0.19" mass="1.2" diaginertia="0.015 0.015 0.002"/>
            <geom type="capsule" fromto="0 0 0 0 0 0.38" size="0.035"/>
            <body name="schunk_link4" pos="0 0 0.38">
              <joint name="schunk_j4" class="wrist" axis="0 0 1" range="-2.8 2.8"/>
              <inertial pos="0 0 0" mass="0.3" diaginertia="0.0006 0.0006 0.0006"/>
              <body name="schunk_link5">
                <joint name="schunk_j5" class="wrist" axis="1 0 0" range="-2.2 2.2"/>
                <inertial pos="0 0 0" mass="0.3" diaginertia="0.0006 0.0006 0.0006"/>
                <geom type="sphere" size="0.04"/>
                <body name="schunk_hand">
                  <joint name="schunk_j6" class="wrist" axis="0 0 1" range="-2.8 2.8"/>
                  <inertial pos="0 0 0.07" mass="0.4" diaginertia="0.001 0.001 0.001"/>
                  <geom type="capsule" fromto="0 0 0 0 0 0.04" size="0.02"/>
                  <!-- Hand frame at the home orientation: x = world x, y = world up, z = world -y. -->
                  <geom name="schunk_fence" type="box" class="hand" pos="0 0.03 0.045" size="0.045 0.03 0.005"
                        friction="0.3 0.005 0.0001"/>
                  <geom name="schunk_palm" type="box" class="hand" pos="0 -0.005 0.085" size="0.045 0.005 0.035"
                        friction="0.5 0.005 0.0001"/>
                  <site name="schunk_hand" pos="0 0 0.085" size="0.01"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <general name="wam_j1" joint="wam_j1" class="servo_big"/>
    <general name="wam_j2" joint="wam_j2" class="servo_big"/>
    <general name="wam_j3" joint="wam_j3" class="servo_big"/>
    <general name="wam_j4" joint="wam_j4" class="servo_small"/>
    <general name="wam_j5" joint="wam_j5" class="servo_small"/>
    <general name="wam_j6" joint="wam_j6" class="servo_small"/>
    <general name="schunk_j1" joint="schunk_j1" class="servo_big"/>
    <general name="schunk_j2" joint="schunk_j2" class="servo_big"/>
    <general name="schunk_j3" joint="schunk_j3" class="servo_big"/>
    <general name="schunk_j4" joint="schunk_j4" class="servo_small"/>
    <general name="schunk_j5" joint="schunk_j5" class="servo_small"/>
    <general name="schunk_j6" joint="schunk_j6" class="servo_small"/>
  </actuator>
</mujoco>
