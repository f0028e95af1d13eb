<!-- seqsync handover scene: one arm (giver, front) picks a block from the table and hands it to
     the other (receiver, back), which puts it into a bin to the right (+x).
     World frame: x to the right, y away from the giver, z up; metres. The arms copy the kinematic
     structure of box_picking.xml (6 joints: base yaw, shoulder pitch, elbow, forearm roll, wrist
     pitch, wrist roll; links 0.42 and 0.38 m), each with a suction-cup gripper: a rubber pad on the
     hand and an <adhesion> actuator on the hand body (ctrl 0 off, 1 on; force = gain x ctrl, spread
     over the pad's contacts). A small suction cup of 40 mm at 40 kPa vacuum holds about 50 N; the
     gain of 20 N holds the 0.2 kg block (1.96 N) through the whole task, where 8 N is the weakest
     gain measured to work and 5 N drops it (docs/simulation.md).

     Contacts: only the block collides (contype 1); table, floor, bin and the pads have contype 0 /
     conaffinity 1, so they touch the block and nothing else; arm links never collide. -->
<mujoco model="seqsync_handover">
  <compiler angle="radian"/>
  <option timestep="0.002" gravity="0 0 -9.81" cone="elliptic" impratio="5" integrator="Euler"/>

  <default>
    <joint damping="30" armature="0.1" limited="true"/>
    <geom contype="0" conaffinity="0" group="1" rgba="0.7 0.7 0.75 1"/>
    <default class="env">
      <geom contype="0" conaffinity="1" group="0" friction="0.6 0.005 0.0001" rgba="0.55 0.4 0.25 1"/>
    </default>
    <default class="wrist">
      <joint damping="3" armature="0.02"/>
    </default>
    <default class="pad">
      <geom contype="0" conaffinity="1" group="0" friction="1 0.005 0.0001" rgba="0.15 0.15 0.2 1"/>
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

    <!-- Table: top at z = 0.75, x in [-0.25, 0.25], y in [-0.25, 0.20]. -->
    <geom name="table" type="box" pos="0 -0.025 0.725" size="0.25 0.225 0.025" class="env"/>
    <geom type="box" pos="0 -0.025 0.35" size="0.03 0.03 0.35" rgba="0.45 0.3 0.2 1"/>

    <!-- Bin to the right on a stand: inner x in [0.30, 0.60], y in [0.10, 0.40], bottom at z = 0.40,
         walls up to z = 0.52. -->
    <geom name="bin_bottom" type="box" pos="0.45 0.25 0.39" size="0.16 0.16 0.01" class="env" rgba="0.4 0.55 0.45 1"/>
    <geom name="bin_left" type="box" pos="0.29 0.25 0.46" size="0.01 0.16 0.06" class="env" rgba="0.4 0.55 0.45 1"/>
    <geom name="bin_right" type="box" pos="0.61 0.25 0.46" size="0.01 0.16 0.06" class="env" rgba="0.4 0.55 0.45 1"/>
    <geom name="bin_front" type="box" pos="0.45 0.09 0.46" size="0.16 0.01 0.06" class="env" rgba="0.4 0.55 0.45 1"/>
    <geom name="bin_back" type="box" pos="0.45 0.41 0.46" size="0.16 0.01 0.06" class="env" rgba="0.4 0.55 0.45 1"/>
    <geom type="box" pos="0.45 0.25 0.19" size="0.14 0.14 0.19" rgba="0.35 0.35 0.45 1"/>

    <!-- The block: 5 x 5 x 8 cm, 0.2 kg (about the density of water: a small bottle), on the table. -->
    <body name="block" pos="-0.05 -0.10 0.79">
      <freejoint name="block"/>
      <geom name="block" type="box" size="0.025 0.025 0.04" mass="0.2" contype="1" conaffinity="1" group="0"
            friction="0.6 0.005 0.0001" rgba="0.2 0.5 0.85 1"/>
    </body>

    <body name="giver_base" pos="-0.2 -0.55 0.70">
      <geom type="cylinder" size="0.09 0.05" rgba="0.3 0.3 0.35 1"/>
      <body name="giver_link1" pos="0 0 0.05">
        <joint name="giver_j1" axis="0 0 1" range="-2.6 2.6"/>
        <inertial pos="0 0 0.06" mass="3" diaginertia="0.02 0.02 0.01"/>
        <geom type="cylinder" pos="0 0 0.06" size="0.06 0.06"/>
        <body name="giver_link2" pos="0 0 0.12">
          <joint name="giver_j2" axis="1 0 0" range="-2.2 2.2"/>
          <inertial pos="0 0 0.21" mass="2" diaginertia="0.03 0.03 0.004"/>
          <geom type="capsule" fromto="0 0 0 0 0 0.42" size="0.045"/>
          <body name="giver_link3" pos="0 0 0.42">
            <joint name="giver_j3" axis="1 0 0" range="-2.7 2.7"/>
            <inertial pos="0 0 0.19" mass="1.2" diaginertia="0.015 0.015 0.002"/>
            <geom type="capsule" fromto="0 0 0 0 0 0.38" size="0.035"/>
            <body name="giver_link4" pos="0 0 0.38">
              <joint name="giver_j4" class="wrist" axis="0 0 1" range="-2.8 2.8"/>
              <inertial pos="0 0 0" mass="0.3" diaginertia="0.0006 0.0006 0.0006"/>
              <body name="giver_link5">
                <joint name="giver_j5" class="wrist" axis="1 0 0" range="-2.2 2.2"/>
                <inertial pos="0 0 0" mass="0.3" diaginertia="0.0006 0.0006 0.0006"/>
                <geom type="sphere" size="0.04"/>
                <body name="giver_hand">
                  <joint name="giver_j6" class="wrist" axis="0 0 1" range="-2.8 2.8"/>
                  <inertial pos="0 0 0.07" mass="0.4" diaginertia="0.001 0.001 0.001"/>
                  <geom type="capsule" fromto="0 0 0 0 0 0.09" size="0.02"/>
                  <!-- Suction pad: 5 x 5 cm, its face along the hand z axis (world -z when picking from above). -->
                  <geom name="giver_pad" type="box" class="pad" pos="0 0 0.095" size="0.025 0.025 0.005"/>
                  <site name="giver_hand" pos="0 0 0.10" size="0.01"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>

    <body name="receiver_base" pos="0 0.80 0.70">
      <geom type="cylinder" size="0.09 0.05" rgba="0.35 0.3 0.3 1"/>
      <body name="receiver_link1" pos="0 0 0.05">
        <joint name="receiver_j1" axis="0 0 1" range="-2.6 2.6"/>
        <inertial pos="0 0 0.06" mass="3" diaginertia="0.02 0.02 0.01"/>
        <geom type="cylinder" pos="0 0 0.06" size="0.06 0.06"/>
        <body name="receiver_link2" pos="0 0 0.12">
          <joint name="receiver_j2" axis="1 0 0" range="-2.2 2.2"/>
          <inertial pos="0 0 0.21" mass="2" diaginertia="0.03 0.03 0.004"/>
          <geom type="capsule" fromto="0 0 0 0 0 0.42" size="0.045"/>
          <body name="receiver_link3" pos="0 0 0.42">
            <joint name="receiver_j3" axis="1 0 0" range="-2.7 2.7"/>
            <inertial pos="0 0 0.19" mass="1.2" diaginertia="0.015 0.015 0.002"/>
            <geom type="capsule" fromto="0 0 0 0 0 0.38" size="0.035"/>
            <body name="receiver_link4" pos="0 0 0.38">
              <joint name="receiver_j4" class="wrist" axis="0 0 1" range="-2.8 2.8"/>
              <inertial pos="0 0 0" mass="0.3" diaginertia="0.0006 0.0006 0.0006"/>
              <body name="receiver_link5">
                <joint name="receiver_j5" class="wrist" axis="1 0 0" range="-2.2 2.2"/>
                <inertial pos="0 0 0" mass="0.3" diaginertia="0.0006 0.0006 0.0006"/>
                <geom type="sphere" size="0.04"/>
                <body name="receiver_hand">
                  <joint name="receiver_j6" class="wrist" axis="0 0 1" range="-2.8 2.8"/>
                  <inertial pos="0 0 0.07" mass="0.4" diaginertia="0.001 0.001 0.001"/>
                  <geom type="capsule" fromto="0 0 0 0 0 0.09" size="0.02"/>
                  <!-- Suction pad: 5 x 5 cm, its face along the hand z axis (world -y at the home orientation). -->
                  <geom name="receiver_pad" type="box" class="pad" pos="0 0 0.095" size="0.025 0.025 0.005"/>
                  <site name="receiver_hand" pos="0 0 0.10" size="0.01"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>

  </worldbody>

  <actuator>
    <general name="giver_j1" joint="giver_j1" class="servo_big"/>
    <general name="giver_j2" joint="giver_j2" class="servo_big"/>
    <general name="giver_j3" joint="giver_j3" class="servo_big"/>
    <general name="giver_j4" joint="giver_j4" class="servo_small"/>
    <general name="giver_j5" joint="giver_j5" class="servo_small"/>
    <general name="giver_j6" joint="giver_j6" class="servo_small"/>
    <general name="receiver_j1" joint="receiver_j1" class="servo_big"/>
    <general name="receiver_j2" joint="receiver_j2" class="servo_big"/>
    <general name="receiver_j3" joint="receiver_j3" class="servo_big"/>
    <general name="receiver_j4" joint="receiver_j4" class="servo_small"/>
    <general name="receiver_j5" joint="receiver_j5" class="servo_small"/>
    <general name="receiver_j6" joint="receiver_j6" class="servo_small"/>
    <!-- The suction cups: adhesion on the hand body's geoms (the pad), 0 = off, 1 = on. -->
    <adhesion name="giver_suction" body="giver_hand" ctrlrange="0 1" gain="20"/>
    <adhesion name="receiver_suction" body="receiver_hand" ctrlrange="0 1" gain="20"/>
  </actuator>
</mujoco>
