<!--
  motionsets arm: a right human arm with 7 hinge joints, for the reaching task.

  Frames: world x forward, y left, z up. The shoulder joint centre is the origin of body "upper_arm".
  Zero posture: arm hanging, elbow straight, forearm neutral (palm facing the body), wrist straight.
  Joints of a body are composed intrinsically in the order written, so the three shoulder hinge angles are
  exactly the Cardan angles of the sequence flexion -> abduction -> rotation (see DEVELOPERS.md).
  Positive: shoulder forward flexion, abduction, internal rotation; elbow flexion; forearm pronation;
  wrist flexion (palm-ward); ulnar deviation. Ranges are human active ranges of motion (degrees; AAOS values,
  rounded), converted by the compiler.

  Segment lengths, masses, centres of mass and radii of gyration are Winter's (Biomechanics and Motor Control of
  Human Movement, 4th ed., 2009, Table 4.1) for a 1.75 m, 75 kg adult; generators.arm.ArmGeometry rescales them
  for any subject after loading (MjSpec), never by templating this file.

  Actuation: one position servo per joint (kp, kv) with gravity compensation of the arm bodies. The policy moves
  the servo set-points (delta joint-position actions); this keeps actions bounded and smooth, matches how the
  study's agent commanded joint targets, and leaves the network to learn kinematics, not to fight gravity.
  ctrlrange is NOT given here: MuJoCo converts joint ranges under angle="degree" but never ctrlrange, so the
  environment clips set-points to the compiled (radian) joint ranges itself.
-->
<mujoco model="motionsets_arm">
  <compiler angle="degree" autolimits="true"/>
  <option timestep="0.002" integrator="implicitfast"/>

  <default>
    <joint type="hinge" damping="0.5" armature="0.02" limited="true"/>
    <geom contype="0" conaffinity="0" rgba="0.85 0.7 0.6 1"/>
    <position kp="150" kv="6" forcelimited="true" forcerange="-80 80"/>
    <default class="wrist">
      <joint damping="0.1" armature="0.005"/>
      <position kp="20" kv="0.6" forcerange="-15 15"/>
    </default>
  </default>

  <visual>
    <global offwidth="640" offheight="480"/>
  </visual>

  <worldbody>
    <light name="key_light" pos="0.5 -1 2.5" dir="-0.2 0.4 -1" directional="true"/>
    <camera name="side_view" pos="0.45 -1.6 1.25" xyaxes="1 0 0 0 0.35 1"/>
    <body name="thorax" pos="0 0 1.10">
      <geom name="thorax_geom" type="box" pos="-0.1 0.18 -0.25" size="0.1 0.18 0.28" rgba="0.5 0.55 0.65 1"/>
      <body name="upper_arm" pos="0 0 0" gravcomp="1">
        <inertial pos="0 0 -0.1419" mass="2.1" diaginertia="0.0231 0.0231 0.0021"/>
        <joint name="shoulder_flexion" axis="0 -1 0" range="-60 180"/>
        <joint name="shoulder_abduction" axis="-1 0 0" range="-60 150"/>
        <joint name="shoulder_rotation" axis="0 0 1" range="-90 90"/>
        <geom name="upper_arm_geom" type="capsule" fromto="0 0 0 0 0 -0.3255" size="0.045"/>
        <body name="forearm" pos="0 0 -0.3255" gravcomp="1">
          <inertial pos="0 0 -0.1099" mass="1.2" diaginertia="0.0072 0.0072 0.0007"/>
          <joint name="elbow_flexion" axis="0 -1 0" range="0 145"/>
          <joint name="forearm_pronation" axis="0 0 1" range="-85 80"/>
          <geom name="forearm_geom" type="capsule" fromto="0 0 0 0 0 -0.2555" size="0.035"/>
          <body name="hand" pos="0 0 -0.2555" gravcomp="1">
            <inertial pos="0 0 -0.0956" mass="0.45" diaginertia="0.0014 0.0014 0.0003"/>
            <joint name="wrist_flexion" class="wrist" axis="1 0 0" range="-70 80"/>
            <joint name="wrist_deviation" class="wrist" axis="0 1 0" range="-20 35"/>
            <geom name="hand_geom" type="box" pos="0 0 -0.0945" size="0.012 0.04 0.0945"/>
            <!-- palm frame: z axis = outward palm normal (faces the body in the zero posture) -->
            <site name="palm" pos="0 0.012 -0.07" zaxis="0 1 0" size="0.01" rgba="0.2 0.4 0.9 1"/>
            <site name="fingertip" pos="0 0 -0.189" size="0.008" rgba="0.9 0.2 0.2 1"/>
          </body>
        </body>
      </body>
    </body>
    <site name="moving_point" pos="0.4 0 0.9" size="0.012" rgba="0.1 0.8 0.2 0.8"/>
  </worldbody>

  <actuator>
    <position name="shoulder_flexion_servo" joint="shoulder_flexion"/>
    <position name="shoulder_abduction_servo" joint="shoulder_abduction"/>
    <position name="shoulder_rotation_servo" joint="shoulder_rotation"/>
    <position name="elbow_flexion_servo" joint="elbow_flexion"/>
    <position name="forearm_pronation_servo" joint="forearm_pronation"/>
    <position name="wrist_flexion_servo" joint="wrist_flexion" class="wrist"/>
    <position name="wrist_deviation_servo" joint="wrist_deviation" class="wrist"/>
  </actuator>
</mujoco>
