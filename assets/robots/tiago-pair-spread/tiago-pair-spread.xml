<mujoco model="tiago-pair-spread">
  <compiler angle="radian"/>
  <default>
    <default class="/"/>
    <default class="left/"/>
    <default class="right/"/>
  </default>
  <asset>
    <mesh name="left/base_collision" class="left/" content_type="model/stl" file="base_collision-789a597f28ad77c39be0525311d53f6048cc11d6.stl"/>
    <mesh name="left/torso_lift_collision_core-ca9be6947125b43a" class="left/" content_type="model/stl" file="torso_lift_collision_core-ca9be6947125b43a-4caa98b3b9f0c54e94a38d9d242f4c9836bb0fd8.stl"/>
    <mesh name="left/torso_lift_collision_shoulder-c64fee202c670910" class="left/" content_type="model/stl" file="torso_lift_collision_shoulder-c64fee202c670910-c58dffc24d26566088202a876879d303c7f8cc0a.stl"/>
    <mesh name="left/torso_lift_collision_neck-8c1e5761049301be" class="left/" content_type="model/stl" file="torso_lift_collision_neck-8c1e5761049301be-2644524d48a44965a4535538113b43e66d4830d0.stl"/>
    <mesh name="left/head_1_collision-2a2a5a2ebd99e3c1" class="left/" content_type="model/stl" file="head_1_collision-2a2a5a2ebd99e3c1-dbb925e4ddfbc51968ac00eafa50fc6a79deeff4.stl"/>
    <mesh name="left/head_2_collision-88f0e9dbdb10c5f1" class="left/" content_type="model/stl" file="head_2_collision-88f0e9dbdb10c5f1-65c46deec57bfb52b45ae1682795175f658b74f8.stl"/>
    <mesh name="left/arm_1_collision-6d71109fa4caea46" class="left/" content_type="model/stl" file="arm_1_collision-6d71109fa4caea46-e4fae711a25e042b351e4a42dc87e1be140a606d.stl"/>
    <mesh name="left/arm_2_collision-11b8e48894dfcfe6" class="left/" content_type="model/stl" file="arm_2_collision-11b8e48894dfcfe6-86d6d66901dd7083f135aef00e25ca5f08c33d0c.stl"/>
    <mesh name="left/arm_3_collision-7f378ff493504e12" class="left/" content_type="model/stl" file="arm_3_collision-7f378ff493504e12-5cd614023e8348622edce6956348d0f17cbc0304.stl"/>
    <mesh name="left/arm_4_collision-ffe538ee7b833141" class="left/" content_type="model/stl" file="arm_4_collision-ffe538ee7b833141-5f1abb3420e42dc19ecdf6cdf5e7a537ac4d69b3.stl"/>
    <mesh name="left/arm_5_collision-6b6f5f7411494944" class="left/" content_type="model/stl" file="arm_5_collision-6b6f5f7411494944-b5b42c05c0abb6f914997793f8c8ac4e3d67cf49.stl"/>
    <mesh name="left/arm_6_collision-c465fcfb7ab9ea9d" class="left/" content_type="model/stl" file="arm_6_collision-c465fcfb7ab9ea9d-deea1eb4a1aa0d86e84e83426654b0166eb436da.stl"/>
    <mesh name="right/base_collision" class="right/" content_type="model/stl" file="base_collision-789a597f28ad77c39be0525311d53f6048cc11d6.stl"/>
    <mesh name="right/torso_lift_collision_core-ca9be6947125b43a" class="right/" content_type="model/stl" file="torso_lift_collision_core-ca9be6947125b43a-4caa98b3b9f0c54e94a38d9d242f4c9836bb0fd8.stl"/>
    <mesh name="right/torso_lift_collision_shoulder-c64fee202c670910" class="right/" content_type="model/stl" file="torso_lift_collision_shoulder-c64fee202c670910-c58dffc24d26566088202a876879d303c7f8cc0a.stl"/>
    <mesh name="right/torso_lift_collision_neck-8c1e5761049301be" class="right/" content_type="model/stl" file="torso_lift_collision_neck-8c1e5761049301be-2644524d48a44965a4535538113b43e66d4830d0.stl"/>
    <mesh name="right/head_1_collision-2a2a5a2ebd99e3c1" class="right/" content_type="model/stl" file="head_1_collision-2a2a5a2ebd99e3c1-dbb925e4ddfbc51968ac00eafa50fc6a79deeff4.stl"/>
    <mesh name="right/head_2_collision-88f0e9dbdb10c5f1" class="right/" content_type="model/stl" file="head_2_collision-88f0e9dbdb10c5f1-65c46deec57bfb52b45ae1682795175f658b74f8.stl"/>
    <mesh name="right/arm_1_collision-6d71109fa4caea46" class="right/" content_type="model/stl" file="arm_1_collision-6d71109fa4caea46-e4fae711a25e042b351e4a42dc87e1be140a606d.stl"/>
    <mesh name="right/arm_2_collision-11b8e48894dfcfe6" class="right/" content_type="model/stl" file="arm_2_collision-11b8e48894dfcfe6-86d6d66901dd7083f135aef00e25ca5f08c33d0c.stl"/>
    <mesh name="right/arm_3_collision-7f378ff493504e12" class="right/" content_type="model/stl" file="arm_3_collision-7f378ff493504e12-5cd614023e8348622edce6956348d0f17cbc0304.stl"/>
    <mesh name="right/arm_4_collision-ffe538ee7b833141" class="right/" content_type="model/stl" file="arm_4_collision-ffe538ee7b833141-5f1abb3420e42dc19ecdf6cdf5e7a537ac4d69b3.stl"/>
    <mesh name="right/arm_5_collision-6b6f5f7411494944" class="right/" content_type="model/stl" file="arm_5_collision-6b6f5f7411494944-b5b42c05c0abb6f914997793f8c8ac4e3d67cf49.stl"/>
    <mesh name="right/arm_6_collision-c465fcfb7ab9ea9d" class="right/" content_type="model/stl" file="arm_6_collision-c465fcfb7ab9ea9d-deea1eb4a1aa0d86e84e83426654b0166eb436da.stl"/>
  </asset>
  <worldbody>
    <site name="left_mount" class="/" group="5" pos="-1.3999999999999999 -1.1000000000000001 0" quat="0.70710678118654757 0 0 0.70710678118654746"/>
    <body pos="-1.3999999999999999 -1.1000000000000001 0" quat="0.70710678118654757 0 0 0.70710678118654746" name="left/">
      <body name="left/base_footprint">
        <inertial pos="0 0 0" mass="0" diaginertia="0 0 0"/>
        <joint name="left/base_x" class="left/" type="slide" axis="1 0 0"/>
        <joint name="left/base_y" class="left/" type="slide" axis="0 1 0"/>
        <joint name="left/base_yaw" class="left/"/>
        <body name="left/base_link" pos="0 0 0.098500000000000004">
          <inertial pos="-1.06e-06 1.0899999999999999e-06 3.8699999999999999e-05" quat="0.037648300000000003 0.69869199999999998 -0.045814800000000003 0.71296099999999996" mass="28.266500000000001" diaginertia="0.550983 0.48344100000000001 0.46511799999999998"/>
          <geom name="left//unnamed_geom_0" class="left/" type="box" size="0.120194 0.21659200000000001 0.225108" pos="-0.0071272899999999997 -1.8300599999999999e-07 0.085456299999999999" quat="0.50928099999999998 0.50925799999999999 -0.490562 0.49054799999999998"/>
          <body name="left/base_antenna_left_link" pos="-0.20100000000000001 0.1062 0.19500000000000001">
            <inertial pos="0 0 0" mass="9.9999999999999995e-07" diaginertia="3.9999999999999998e-11 3.9999999999999998e-11 3.9999999999999998e-11"/>
            <geom name="left//unnamed_geom_1" class="left/" type="cylinder" size="0.0050000000000000001 0.085000000000000006" pos="0 0 0.085000000000000006"/>
          </body>
          <body name="left/base_antenna_right_link" pos="-0.20100000000000001 -0.1062 0.19500000000000001">
            <inertial pos="0 0 0" mass="9.9999999999999995e-07" diaginertia="3.9999999999999998e-11 3.9999999999999998e-11 3.9999999999999998e-11"/>
            <geom name="left//unnamed_geom_2" class="left/" type="cylinder" size="0.0050000000000000001 0.085000000000000006" pos="0 0 0.085000000000000006"/>
          </body>
          <body name="left/base_imu_link" pos="0.10170999999999999 0 0.11282" quat="0 -0.70710700000000004 0.70710700000000004 0">
            <inertial pos="0 0 0" mass="0.01" diaginertia="9.9999999999999995e-07 9.9999999999999995e-07 9.9999999999999995e-07"/>
          </body>
          <body name="left/wheel_right_link" pos="0 -0.20219999999999999 0" quat="0.70710700000000004 -0.70710700000000004 0 0">
            <inertial pos="0 0 -0.0020699999999999998" quat="0.296456 0.64195899999999995 -0.296458 0.64196299999999995" mass="1.82362" diaginertia="0.0083923999999999995 0.0049974700000000004 0.0049973800000000001"/>
            <geom name="left//unnamed_geom_3" class="left/" type="cylinder" size="0.098500000000000004 0.02"/>
          </body>
          <body name="left/wheel_left_link" pos="0 0.20219999999999999 0" quat="0.70710700000000004 -0.70710700000000004 0 0">
            <inertial pos="0 0 0.0020699999999999998" quat="0.64195899999999995 0.296456 -0.64196299999999995 0.296458" mass="1.82362" diaginertia="0.0083923999999999995 0.0049974700000000004 0.0049973800000000001"/>
            <geom name="left//unnamed_geom_4" class="left/" type="cylinder" size="0.098500000000000004 0.02"/>
          </body>
          <body name="left/caster_front_right_1_link" pos="0.16950000000000001 -0.10199999999999999 -0.033500000000000002">
            <inertial pos="-0.01108 3.0000000000000001e-05 -0.029999999999999999" quat="0.97157099999999996 0.000122007 -0.23672499999999999 -0.0032073800000000001" mass="0.10100000000000001" diaginertia="3.1652800000000003e-05 2.7670499999999999e-05 1.34176e-05"/>
            <body name="left/caster_front_right_2_link" pos="-0.016 0 -0.040000000000000001" quat="0.70710700000000004 -0.70710700000000004 0 0">
              <inertial pos="0 0 0" quat="0.5 0.5 -0.5 0.5" mass="0.036769999999999997" diaginertia="1.2819999999999999e-05 7.5522100000000002e-06 7.5522100000000002e-06"/>
              <geom name="left//unnamed_geom_5" class="left/" size="0.025000000000000001"/>
            </body>
          </body>
          <body name="left/caster_front_left_1_link" pos="0.16950000000000001 0.10199999999999999 -0.033500000000000002">
            <inertial pos="-0.01108 3.0000000000000001e-05 -0.029999999999999999" quat="0.97157099999999996 0.000122007 -0.23672499999999999 -0.0032073800000000001" mass="0.10100000000000001" diaginertia="3.1652800000000003e-05 2.7670499999999999e-05 1.34176e-05"/>
            <body name="left/caster_front_left_2_link" pos="-0.016 0 -0.040000000000000001" quat="0.70710700000000004 -0.70710700000000004 0 0">
              <inertial pos="0 0 0" quat="0.5 0.5 -0.5 0.5" mass="0.036769999999999997" diaginertia="1.2819999999999999e-05 7.5522100000000002e-06 7.5522100000000002e-06"/>
              <geom name="left//unnamed_geom_6" class="left/" size="0.025000000000000001"/>
            </body>
          </body>
          <body name="left/caster_back_right_1_link" pos="-0.17349999999999999 -0.10199999999999999 -0.033500000000000002">
            <inertial pos="-0.01108 3.0000000000000001e-05 -0.029999999999999999" quat="0.97157099999999996 0.000122007 -0.23672499999999999 -0.0032073800000000001" mass="0.10100000000000001" diaginertia="3.1652800000000003e-05 2.7670499999999999e-05 1.34176e-05"/>
            <body name="left/caster_back_right_2_link" pos="-0.016 0 -0.040000000000000001" quat="0.70710700000000004 -0.70710700000000004 0 0">
              <inertial pos="0 0 0" quat="0.5 0.5 -0.5 0.5" mass="0.036769999999999997" diaginertia="1.2819999999999999e-05 7.5522100000000002e-06 7.5522100000000002e-06"/>
              <geom name="left//unnamed_geom_7" class="left/" size="0.025000000000000001"/>
            </body>
          </body>
          <body name="left/caster_back_left_1_link" pos="-0.17349999999999999 0.10199999999999999 -0.033500000000000002">
            <inertial pos="-0.01108 3.0000000000000001e-05 -0.029999999999999999" quat="0.97157099999999996 0.000122007 -0.23672499999999999 -0.0032073800000000001" mass="0.10100000000000001" diaginertia="3.1652800000000003e-05 2.7670499999999999e-05 1.34176e-05"/>
            <body name="left/caster_back_left_2_link" pos="-0.016 0 -0.040000000000000001" quat="0.70710700000000004 -0.70710700000000004 0 0">
              <inertial pos="0 0 0" quat="0.5 0.5 -0.5 0.5" mass="0.036769999999999997" diaginertia="1.2819999999999999e-05 7.5522100000000002e-06 7.5522100000000002e-06"/>
              <geom name="left//unnamed_geom_8" class="left/" size="0.025000000000000001"/>
            </body>
          </body>
          <body name="left/torso_fixed_link" pos="-0.062 0 0.193">
            <inertial pos="0.02435 -0.00464 0.159" quat="0.71382100000000004 0.026797100000000001 0.028980499999999999 0.69921500000000003" mass="14.0136" diaginertia="0.40578399999999998 0.38533099999999998 0.075067200000000001"/>
            <geom name="left//unnamed_geom_9" class="left/" type="box" size="0.20000000000000001 0.125 0.02" pos="0.085000000000000006 0 0.02"/>
            <geom name="left//unnamed_geom_10" class="left/" type="box" size="0.125 0.125 0.050000000000000003" pos="0 0 0.050000000000000003"/>
            <body name="left/torso_lift_link" pos="0 0 0.59699999999999998">
              <inertial pos="0.043610000000000003 -0.00116 -0.17333999999999999" quat="0.56253600000000004 0.040011199999999997 -0.0036573899999999999 0.82579599999999997" mass="6.9319800000000003" diaginertia="0.25046499999999999 0.244703 0.089365200000000006"/>
              <joint name="left/torso_lift_joint" class="left/" type="slide" range="0 0.34999999999999998" actuatorfrcrange="-2000 2000" damping="1000"/>
              <geom name="left//unnamed_geom_11" class="left/" type="box" size="0.116949 0.13494 0.21513699999999999" pos="-0.0092468099999999994 -7.7016900000000005e-06 -0.22248499999999999" quat="0.99758199999999997 -0.00061557799999999998 -0.069487199999999999 -0.00127425"/>
              <geom name="left//unnamed_geom_12" class="left/" type="box" size="0.046807099999999997 0.047373499999999999 0.047393100000000001" pos="0.154139 0.014340800000000001 -0.211696" quat="0.542072 0.45404600000000001 -0.45404600000000001 0.542072"/>
              <geom name="left//unnamed_geom_13" class="left/" type="box" size="0.044097699999999997 0.065393800000000002 0.068530499999999994" pos="0.165516 -8.6558300000000001e-05 -0.051927399999999999" quat="0.0016158500000000001 0.55671099999999996 -0.0017147200000000001 0.83070299999999997"/>
              <body name="left/head_1_link" pos="0.182 0 0">
                <inertial pos="-0.0050800000000000003 0.0023700000000000001 0.072289999999999993" quat="0.68866899999999998 -0.097397899999999996 -0.10183399999999999 0.71125099999999997" mass="0.62219999999999998" diaginertia="0.00140223 0.0012196799999999999 0.00086108300000000001"/>
                <geom name="left//unnamed_geom_14" class="left/" type="box" size="0.0410465 0.066694199999999995 0.075786800000000001" pos="0.0077408599999999996 -3.85219e-08 0.088601600000000003" quat="0.69600300000000004 0.124816 0.124818 0.69600399999999996"/>
                <body name="left/head_2_link" pos="0.0050000000000000001 0 0.098000000000000004" quat="0.70710700000000004 0.70710700000000004 0 0">
                  <inertial pos="0.047 0.055419999999999997 0.00022000000000000001" quat="0.90645399999999998 0.000407618 -0.00183044 0.42230000000000001" mass="0.66122999999999998" diaginertia="0.0054399899999999996 0.0040410400000000001 0.00313197"/>
                  <geom name="left//unnamed_geom_15" class="left/" type="box" size="0.063167600000000004 0.086584900000000006 0.117256" pos="0.021933299999999999 0.048371699999999997 -4.26779e-05" quat="0.55655900000000003 3.0100600000000001e-05 -0.00013905100000000001 0.83080799999999999"/>
                  <body name="left/xtion_link" pos="0.090800000000000006 0.080000000000000002 0" quat="0.70710700000000004 -0.70710700000000004 0 0">
                    <inertial pos="-0.0093600000000000003 -3.0000000000000001e-05 -0.0027299999999999998" quat="0.67475099999999999 0.67475099999999999 -0.211449 0.211449" mass="0.21970000000000001" diaginertia="4.3103e-06 4.2555600000000001e-06 8.0270000000000003e-08"/>
                    <body name="left/xtion_optical_frame" quat="0.5 -0.5 0.5 -0.5">
                      <inertial pos="0 0 0" mass="0.001" diaginertia="1.0000000000000001e-05 1.0000000000000001e-05 1.0000000000000001e-05"/>
                    </body>
                    <body name="left/xtion_depth_frame" pos="0 0.047 0">
                      <inertial pos="0 0 0" mass="0.001" diaginertia="1.0000000000000001e-05 1.0000000000000001e-05 1.0000000000000001e-05"/>
                      <body name="left/xtion_depth_optical_frame" quat="0.5 -0.5 0.5 -0.5">
                        <inertial pos="0 0 0" mass="0.001" diaginertia="1.0000000000000001e-05 1.0000000000000001e-05 1.0000000000000001e-05"/>
                      </body>
                    </body>
                    <body name="left/xtion_rgb_frame" pos="0 0.021999999999999999 0">
                      <inertial pos="0 0 0" mass="0.001" diaginertia="1.0000000000000001e-05 1.0000000000000001e-05 1.0000000000000001e-05"/>
                      <body name="left/xtion_rgb_optical_frame" quat="0.5 -0.5 0.5 -0.5">
                        <inertial pos="0 0 0" mass="0.001" diaginertia="1.0000000000000001e-05 1.0000000000000001e-05 1.0000000000000001e-05"/>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
              <body name="left/arm_1_link" pos="0.15504999999999999 0.014 -0.151" quat="0.70710700000000004 0 0 -0.70710700000000004">
                <inertial pos="0.063989000000000004 0.022546 -0.014607999999999999" quat="0.33701100000000001 0.74540399999999996 0.166715 0.55045699999999997" mass="2.0830799999999998" diaginertia="0.010519300000000001 0.0085343899999999993 0.0019859500000000002"/>
                <joint name="left/arm_1_joint" class="left/" range="0 2.7488899999999998" actuatorfrcrange="-39 39" damping="1" frictionloss="1"/>
                <geom name="left//unnamed_geom_16" class="left/" type="capsule" size="0.038508500000000001 0.090098200000000003" pos="0.074014399999999994 0.0273377 -0.0122177" quat="-0.127189 0.79251099999999997 0.146088 0.57828000000000002"/>
                <body name="left/arm_2_link" pos="0.125 0.016500000000000001 -0.031" quat="0.70710700000000004 0.70710700000000004 0 0">
                  <inertial pos="0.035263999999999997 0.00032699999999999998 0.008489" quat="-0.079601099999999994 0.659053 -0.067519300000000004 0.74481799999999998" mass="1.7925" diaginertia="0.0048332599999999998 0.0047024199999999997 0.00163532"/>
                  <joint name="left/arm_2_joint" class="left/" range="-1.5708 1.09083" actuatorfrcrange="-39 39" damping="1" frictionloss="1"/>
                  <geom name="left//unnamed_geom_17" class="left/" type="capsule" size="0.042926800000000001 0.040458599999999997" pos="0.0229205 7.2538000000000002e-05 0.0077667700000000001" quat="0.0055514900000000001 0.83692500000000003 0.0083592700000000002 0.54722599999999999"/>
                  <body name="left/arm_3_link" pos="0.089499999999999996 0 0.0015" quat="0.5 -0.5 -0.5 0.5">
                    <inertial pos="-0.0079559999999999995 0.0053680000000000004 -0.13632" quat="0.51589099999999999 -0.051661600000000002 0.00075692200000000004 0.85509500000000005" mass="2.2758600000000002" diaginertia="0.018716699999999999 0.018183499999999998 0.00260385"/>
                    <joint name="left/arm_3_joint" class="left/" range="-3.5342899999999999 1.5708" actuatorfrcrange="-17.859999999999999 17.859999999999999" damping="1" frictionloss="1"/>
                    <geom name="left//unnamed_geom_18" class="left/" type="capsule" size="0.046527899999999997 0.10552599999999999" pos="-0.0086485099999999999 0.0054021599999999996 -0.12562699999999999" quat="0.84130099999999997 0.053328599999999997 0.014056000000000001 0.53774599999999995"/>
                    <body name="left/arm_4_link" pos="-0.02 -0.027 -0.222" quat="0.5 -0.5 -0.5 -0.5">
                      <inertial pos="-0.095658000000000007 0.014666 0.018133" quat="0.16997200000000001 0.62042600000000003 0.207646 0.73692899999999995" mass="1.89279" diaginertia="0.012493499999999999 0.011658699999999999 0.0022368000000000002"/>
                      <joint name="left/arm_4_joint" class="left/" range="-0.39269900000000002 2.3561899999999998" actuatorfrcrange="-17.859999999999999 17.859999999999999" damping="1" frictionloss="1"/>
                      <geom name="left//unnamed_geom_19" class="left/" type="capsule" size="0.046595999999999999 0.086534299999999995" pos="-0.076798500000000006 0.0112132 0.021327599999999999" quat="-0.094120700000000002 0.71919699999999998 -0.17921699999999999 0.66466400000000003"/>
                      <body name="left/arm_5_link" pos="-0.16200000000000001 0.02 0.027" quat="0.70710700000000004 0 -0.70710700000000004 0">
                        <inertial pos="3.0000000000000001e-05 -0.00027999999999999998 0.078310000000000005" quat="0.999919 -0.0078668799999999997 0.0059316100000000004 0.0079983599999999995" mass="1.0742400000000001" diaginertia="0.0016802 0.0016032799999999999 0.00040352299999999998"/>
                        <joint name="left/arm_5_joint" class="left/" range="-2.0943999999999998 2.0943999999999998" actuatorfrcrange="-3 3" damping="1" frictionloss="1"/>
                        <geom name="left//unnamed_geom_20" class="left/" type="capsule" size="0.047291699999999999 0.057630399999999998" pos="-0.000112046 6.4055799999999997e-05 0.089238700000000004" quat="0.99999800000000005 -2.8241900000000001e-05 0.001418 -0.0016112800000000001"/>
                        <body name="left/arm_6_link" pos="0 0 0.14999999999999999" quat="0.5 -0.5 -0.5 -0.5">
                          <inertial pos="0.0053099999999999996 0.00021000000000000001 2.0000000000000002e-05" quat="0 0.70710700000000004 0 0.70710700000000004" mass="0.28721999999999998" diaginertia="0.000126 0.000106 5.8999999999999998e-05"/>
                          <joint name="left/arm_6_joint" class="left/" range="-1.4137200000000001 1.4137200000000001" actuatorfrcrange="-6.5999999999999996 6.5999999999999996" damping="1" frictionloss="1"/>
                          <geom name="left//unnamed_geom_21" class="left/" type="capsule" size="0.024182100000000002 0.026660799999999998" pos="0.0049899200000000001 -0.00018204399999999999 6.8586599999999998e-05" quat="0.0141651 0.70501899999999995 -0.0141625 0.70890500000000001"/>
                          <body name="left/arm_7_link" quat="0.5 0.5 0.5 0.5">
                            <inertial pos="0.00011 -0.00034000000000000002 0.024049999999999998" mass="0.05935" diaginertia="1.4e-05 1.4e-05 3.9999999999999998e-06"/>
                            <joint name="left/arm_7_joint" class="left/" range="-2.0943999999999998 2.0943999999999998" actuatorfrcrange="-6.5999999999999996 6.5999999999999996" damping="1" frictionloss="1"/>
                            <body name="left/arm_tool_link" pos="0 0 0.045999999999999999" quat="-0.5 0.5 0.5 0.5">
                              <inertial pos="0 0 0" mass="0.10000000000000001" diaginertia="3.9999999999999998e-06 3.9999999999999998e-06 3.9999999999999998e-06"/>
                              <geom name="left//unnamed_geom_22" class="left/" type="cylinder" size="0.0050000000000000001 0.0025000000000000001" pos="0.001 0 0" quat="0.70710700000000004 0 0.70710700000000004 0"/>
                              <body name="left/wrist_ft_link" pos="0.0078499999999999993 0 0" quat="0.5 0.5 0.5 0.5">
                                <inertial pos="0 0 0" mass="0.10000000000000001" diaginertia="3.9999999999999998e-06 3.9999999999999998e-06 3.9999999999999998e-06"/>
                                <geom name="left//unnamed_geom_23" class="left/" type="cylinder" size="0.022499999999999999 0.0078499999999999993"/>
                                <site name="left/wrist_ft_link" class="left/" group="5"/>
                                <body name="left/wrist_ft_tool_link" pos="0 0 0.012725" quat="0.5 -0.5 -0.5 -0.5">
                                  <inertial pos="0 0 0" mass="0.10000000000000001" diaginertia="3.9999999999999998e-06 3.9999999999999998e-06 3.9999999999999998e-06"/>
                                  <geom name="left//unnamed_geom_24" class="left/" type="cylinder" size="0.025000000000000001 0.004875" quat="0.70710700000000004 0 0.70710700000000004 0"/>
                                  <body name="left/hand_tool_link">
                                    <inertial pos="0 0 0" mass="0.0001" diaginertia="1.0000000000000001e-05 1.0000000000000001e-05 1.0000000000000001e-05"/>
                                  </body>
                                  <body name="left/hand_palm_link">
                                    <inertial pos="0.064100000000000004 -0.0022000000000000001 0.0020999999999999999" quat="0.47904200000000002 0.52557399999999999 0.49539800000000001 0.49886999999999998" mass="0.40000000000000002" diaginertia="0.00081235699999999999 0.00065612400000000001 0.00030438999999999998"/>
                                    <body name="left/hand_thumb_link">
                                      <inertial pos="0 0 0" mass="0.050000000000000003" diaginertia="0.001 0.001 0.001"/>
                                    </body>
                                    <body name="left/hand_index_link">
                                      <inertial pos="0 0 0" mass="0.050000000000000003" diaginertia="0.001 0.001 0.001"/>
                                    </body>
                                    <body name="left/hand_mrl_link">
                                      <inertial pos="0 0 0" mass="0.050000000000000003" diaginertia="0.001 0.001 0.001"/>
                                    </body>
                                    <body name="left/hand_thumb_abd_link" pos="0.0901 0.0134 0.037999999999999999" quat="0.843391 0 -0.5373 0">
                                      <inertial pos="-0.0132 0.0037000000000000002 -0.0016999999999999999" mass="0.014" diaginertia="0.001 0.001 0.001"/>
                                      <body name="left/hand_thumb_virtual_1_link" pos="0.022499999999999999 0.0030000000000000001 0" quat="0.84075599999999995 -0.54141499999999998 0 0">
                                        <inertial pos="0.0064999999999999997 0 0" mass="0.01" diaginertia="0.001 0.001 0.001"/>
                                        <body name="left/hand_thumb_flex_1_link" pos="0.012999999999999999 0 0">
                                          <inertial pos="0.0047000000000000002 0.0030999999999999999 0" mass="0.0089999999999999993" diaginertia="0.001 0.001 0.001"/>
                                          <body name="left/hand_thumb_virtual_2_link" pos="0.0089999999999999993 0 0">
                                            <inertial pos="0.0064999999999999997 0 0" mass="0.01" diaginertia="0.001 0.001 0.001"/>
                                            <body name="left/hand_thumb_flex_2_link" pos="0.012999999999999999 0 0">
                                              <inertial pos="0.0095999999999999992 0.0030000000000000001 0" mass="0.014999999999999999" diaginertia="0.001 0.001 0.001"/>
                                            </body>
                                          </body>
                                        </body>
                                      </body>
                                    </body>
                                    <body name="left/hand_index_abd_link" pos="0.1265 0.0041999999999999997 0.026499999999999999" quat="0.68301299999999998 -0.68301299999999998 -0.18301300000000001 -0.18301300000000001">
                                      <inertial pos="-0.0018 0 0.0028" mass="0.017999999999999999" diaginertia="0.001 0.001 0.001"/>
                                      <body name="left/hand_index_virtual_1_link" pos="0.0089999999999999993 0 0" quat="0.70710700000000004 0.70710700000000004 0 0">
                                        <inertial pos="0.0064999999999999997 0 0" mass="0.01" diaginertia="0.001 0.001 0.001"/>
                                        <body name="left/hand_index_flex_1_link" pos="0.012999999999999999 0 0">
                                          <inertial pos="0.0047000000000000002 0.0030999999999999999 0" mass="0.0089999999999999993" diaginertia="0.001 0.001 0.001"/>
                                          <body name="left/hand_index_virtual_2_link" pos="0.0089999999999999993 0 0">
                                            <inertial pos="0.0064999999999999997 0 0" mass="0.01" diaginertia="0.001 0.001 0.001"/>
                                            <body name="left/hand_index_flex_2_link" pos="0.012999999999999999 0 0">
                                              <inertial pos="0.0047000000000000002 0.0030999999999999999 0" mass="0.0089999999999999993" diaginertia="0.001 0.001 0.001"/>
                                              <body name="left/hand_index_virtual_3_link" pos="0.0089999999999999993 0 0">
                                                <inertial pos="0.0064999999999999997 0 0" mass="0.01" diaginertia="0.001 0.001 0.001"/>
                                                <body name="left/hand_index_flex_3_link" pos="0.012999999999999999 0 0">
                                                  <inertial pos="0.0095999999999999992 0.0030000000000000001 0" mass="0.014999999999999999" diaginertia="0.001 0.001 0.001"/>
                                                </body>
                                              </body>
                                            </body>
                                          </body>
                                        </body>
                                      </body>
                                    </body>
                                    <body name="left/hand_middle_abd_link" pos="0.13350000000000001 0.0041999999999999997 0.0070000000000000001" quat="0.70710700000000004 -0.70710700000000004 0 0">
                                      <inertial pos="-0.0018 0 0.0028" mass="0.017999999999999999" diaginertia="0.001 0.001 0.001"/>
                                      <body name="left/hand_middle_virtual_1_link" pos="0.0089999999999999993 0 0" quat="0.70710700000000004 0.70710700000000004 0 0">
                                        <inertial pos="0.0064999999999999997 0 0" mass="0.01" diaginertia="0.001 0.001 0.001"/>
                                        <body name="left/hand_middle_flex_1_link" pos="0.012999999999999999 0 0">
                                          <inertial pos="0.0047000000000000002 0.0030999999999999999 0" mass="0.0089999999999999993" diaginertia="0.001 0.001 0.001"/>
                                          <body name="left/hand_middle_virtual_2_link" pos="0.0089999999999999993 0 0">
                                            <inertial pos="0.0064999999999999997 0 0" mass="0.01" diaginertia="0.001 0.001 0.001"/>
                                            <body name="left/hand_middle_flex_2_link" pos="0.012999999999999999 0 0">
                                              <inertial pos="0.0047000000000000002 0.0030999999999999999 0" mass="0.0089999999999999993" diaginertia="0.001 0.001 0.001"/>
                                              <body name="left/hand_middle_virtual_3_link" pos="0.0089999999999999993 0 0">
                                                <inertial pos="0.0064999999999999997 0 0" mass="0.01" diaginertia="0.001 0.001 0.001"/>
                                                <body name="left/hand_middle_flex_3_link" pos="0.012999999999999999 0 0">
                                                  <inertial pos="0.0095999999999999992 0.0030000000000000001 0" mass="0.014999999999999999" diaginertia="0.001 0.001 0.001"/>
                                                </body>
                                              </body>
                                            </body>
                                          </body>
                                        </body>
                                      </body>
                                    </body>
                                    <body name="left/hand_ring_abd_link" pos="0.1265 0.0041999999999999997 -0.012500000000000001" quat="0.70105700000000004 -0.70105700000000004 0.092296000000000003 0.092296000000000003">
                                      <inertial pos="-0.0018 0 0.0028" mass="0.017999999999999999" diaginertia="0.001 0.001 0.001"/>
                                      <body name="left/hand_ring_virtual_1_link" pos="0.0089999999999999993 0 0" quat="0.70710700000000004 0.70710700000000004 0 0">
                                        <inertial pos="0.0064999999999999997 0 0" mass="0.01" diaginertia="0.001 0.001 0.001"/>
                                        <body name="left/hand_ring_flex_1_link" pos="0.012999999999999999 0 0">
                                          <inertial pos="0.0047000000000000002 0.0030999999999999999 0" mass="0.0089999999999999993" diaginertia="0.001 0.001 0.001"/>
                                          <body name="left/hand_ring_virtual_2_link" pos="0.0089999999999999993 0 0">
                                            <inertial pos="0.0064999999999999997 0 0" mass="0.01" diaginertia="0.001 0.001 0.001"/>
                                            <body name="left/hand_ring_flex_2_link" pos="0.012999999999999999 0 0">
                                              <inertial pos="0.0047000000000000002 0.0030999999999999999 0" mass="0.0089999999999999993" diaginertia="0.001 0.001 0.001"/>
                                              <body name="left/hand_ring_virtual_3_link" pos="0.0089999999999999993 0 0">
                                                <inertial pos="0.0064999999999999997 0 0" mass="0.01" diaginertia="0.001 0.001 0.001"/>
                                                <body name="left/hand_ring_flex_3_link" pos="0.012999999999999999 0 0">
                                                  <inertial pos="0.0095999999999999992 0.0030000000000000001 0" mass="0.014999999999999999" diaginertia="0.001 0.001 0.001"/>
                                                </body>
                                              </body>
                                            </body>
                                          </body>
                                        </body>
                                      </body>
                                    </body>
                                    <body name="left/hand_little_abd_link" pos="0.11650000000000001 0.0041999999999999997 -0.032000000000000001" quat="0.68301299999999998 -0.68301299999999998 0.18301300000000001 0.18301300000000001">
                                      <inertial pos="-0.0018 0 0.0028" mass="0.017999999999999999" diaginertia="0.001 0.001 0.001"/>
                                      <body name="left/hand_little_virtual_1_link" pos="0.0089999999999999993 0 0" quat="0.70710700000000004 0.70710700000000004 0 0">
                                        <inertial pos="0.0064999999999999997 0 0" mass="0.01" diaginertia="0.001 0.001 0.001"/>
                                        <body name="left/hand_little_flex_1_link" pos="0.012999999999999999 0 0">
                                          <inertial pos="0.0047000000000000002 0.0030999999999999999 0" mass="0.0089999999999999993" diaginertia="0.001 0.001 0.001"/>
                                          <body name="left/hand_little_virtual_2_link" pos="0.0089999999999999993 0 0">
                                            <inertial pos="0.0064999999999999997 0 0" mass="0.01" diaginertia="0.001 0.001 0.001"/>
                                            <body name="left/hand_little_flex_2_link" pos="0.012999999999999999 0 0">
                                              <inertial pos="0.0047000000000000002 0.0030999999999999999 0" mass="0.0089999999999999993" diaginertia="0.001 0.001 0.001"/>
                                              <body name="left/hand_little_virtual_3_link" pos="0.0089999999999999993 0 0">
                                                <inertial pos="0.0064999999999999997 0 0" mass="0.01" diaginertia="0.001 0.001 0.001"/>
                                                <body name="left/hand_little_flex_3_link" pos="0.012999999999999999 0 0">
                                                  <inertial pos="0.0095999999999999992 0.0030000000000000001 0" mass="0.014999999999999999" diaginertia="0.001 0.001 0.001"/>
                                                </body>
                                              </body>
                                            </body>
                                          </body>
                                        </body>
                                      </body>
                                    </body>
                                    <body name="left/hand_grasping_frame" pos="0.13 0.02 0">
                                      <inertial pos="0 0 0" mass="0" diaginertia="0 0 0"/>
                                      <site name="left/hand_grasping_frame" class="left/" group="5"/>
                                    </body>
                                  </body>
                                  <body name="left/hand_safety_box" pos="0.10000000000000001 0.02 0.02">
                                    <inertial pos="0 0 0" mass="0.0001" diaginertia="0.0001 0.0001 0.0001"/>
                                    <geom name="left//unnamed_geom_25" class="left/" type="box" size="0.10000000000000001 0.057500000000000002 0.089999999999999997"/>
                                  </body>
                                </body>
                              </body>
                            </body>
                          </body>
                        </body>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
          <body name="left/torso_fixed_column_link" pos="-0.062 0 0.19500000000000001">
            <inertial pos="0 0 0" mass="0.01" diaginertia="9.9999999999999995e-07 9.9999999999999995e-07 9.9999999999999995e-07"/>
            <geom name="left//unnamed_geom_26" class="left/" type="box" size="0.115 0.115 0.27500000000000002" pos="0 0 0.27500000000000002"/>
          </body>
        </body>
        <body name="left/base_cover_link" pos="0 0 0.13">
          <inertial pos="0.22414000000000001 2.0000000000000002e-05 0.046809999999999997" quat="0.00049531399999999995 0.70682400000000001 -0.00044217099999999999 0.70738900000000005" mass="0.25821" diaginertia="0.00038497100000000001 0.00028335099999999999 0.000237192"/>
        </body>
        <body name="left/rgbd_laser_link" pos="-0.90000000000000002 0 0">
          <inertial pos="0 0 0" mass="0.0001" diaginertia="0.0001 0.0001 0.0001"/>
        </body>
      </body>
    </body>
    <site name="right_mount" class="/" group="5" pos="1.3999999999999999 -1.1000000000000001 0" quat="0.70710678118654757 0 0 0.70710678118654746"/>
    <body pos="1.3999999999999999 -1.1000000000000001 0" quat="0.70710678118654757 0 0 0.70710678118654746" name="right/">
      <body name="right/base_footprint">
        <inertial pos="0 0 0" mass="0" diaginertia="0 0 0"/>
        <joint name="right/base_x" class="right/" type="slide" axis="1 0 0"/>
        <joint name="right/base_y" class="right/" type="slide" axis="0 1 0"/>
        <joint name="right/base_yaw" class="right/"/>
        <body name="right/base_link" pos="0 0 0.098500000000000004">
          <inertial pos="-1.06e-06 1.0899999999999999e-06 3.8699999999999999e-05" quat="0.037648300000000003 0.69869199999999998 -0.045814800000000003 0.71296099999999996" mass="28.266500000000001" diaginertia="0.550983 0.48344100000000001 0.46511799999999998"/>
          <geom name="right//unnamed_geom_0" class="right/" type="box" size="0.120194 0.21659200000000001 0.225108" pos="-0.0071272899999999997 -1.8300599999999999e-07 0.085456299999999999" quat="0.50928099999999998 0.50925799999999999 -0.490562 0.49054799999999998"/>
          <body name="right/base_antenna_left_link" pos="-0.20100000000000001 0.1062 0.19500000000000001">
            <inertial pos="0 0 0" mass="9.9999999999999995e-07" diaginertia="3.9999999999999998e-11 3.9999999999999998e-11 3.9999999999999998e-11"/>
            <geom name="right//unnamed_geom_1" class="right/" type="cylinder" size="0.0050000000000000001 0.085000000000000006" pos="0 0 0.085000000000000006"/>
          </body>
          <body name="right/base_antenna_right_link" pos="-0.20100000000000001 -0.1062 0.19500000000000001">
            <inertial pos="0 0 0" mass="9.9999999999999995e-07" diaginertia="3.9999999999999998e-11 3.9999999999999998e-11 3.9999999999999998e-11"/>
            <geom name="right//unnamed_geom_2" class="right/" type="cylinder" size="0.0050000000000000001 0.085000000000000006" pos="0 0 0.085000000000000006"/>
          </body>
          <body name="right/base_imu_link" pos="0.10170999999999999 0 0.11282" quat="0 -0.70710700000000004 0.70710700000000004 0">
            <inertial pos="0 0 0" mass="0.01" diaginertia="9.9999999999999995e-07 9.9999999999999995e-07 9.9999999999999995e-07"/>
          </body>
          <body name="right/wheel_right_link" pos="0 -0.20219999999999999 0" quat="0.70710700000000004 -0.70710700000000004 0 0">
            <inertial pos="0 0 -0.0020699999999999998" quat="0.296456 0.64195899999999995 -0.296458 0.64196299999999995" mass="1.82362" diaginertia="0.0083923999999999995 0.0049974700000000004 0.0049973800000000001"/>
            <geom name="right//unnamed_geom_3" class="right/" type="cylinder" size="0.098500000000000004 0.02"/>
          </body>
          <body name="right/wheel_left_link" pos="0 0.20219999999999999 0" quat="0.70710700000000004 -0.70710700000000004 0 0">
            <inertial pos="0 0 0.0020699999999999998" quat="0.64195899999999995 0.296456 -0.64196299999999995 0.296458" mass="1.82362" diaginertia="0.0083923999999999995 0.0049974700000000004 0.0049973800000000001"/>
            <geom name="right//unnamed_geom_4" class="right/" type="cylinder" size="0.098500000000000004 0.02"/>
          </body>
          <body name="right/caster_front_right_1_link" pos="0.16950000000000001 -0.10199999999999999 -0.033500000000000002">
            <inertial pos="-0.01108 3.0000000000000001e-05 -0.029999999999999999" quat="0.97157099999999996 0.000122007 -0.23672499999999999 -0.0032073800000000001" mass="0.10100000000000001" diaginertia="3.1652800000000003e-05 2.7670499999999999e-05 1.34176e-05"/>
            <body name="right/caster_front_right_2_link" pos="-0.016 0 -0.040000000000000001" quat="0.70710700000000004 -0.70710700000000004 0 0">
              <inertial pos="0 0 0" quat="0.5 0.5 -0.5 0.5" mass="0.036769999999999997" diaginertia="1.2819999999999999e-05 7.5522100000000002e-06 7.5522100000000002e-06"/>
              <geom name="right//unnamed_geom_5" class="right/" size="0.025000000000000001"/>
            </body>
          </body>
          <body name="right/caster_front_left_1_link" pos="0.16950000000000001 0.10199999999999999 -0.033500000000000002">
            <inertial pos="-0.01108 3.0000000000000001e-05 -0.029999999999999999" quat="0.97157099999999996 0.000122007 -0.23672499999999999 -0.0032073800000000001" mass="0.10100000000000001" diaginertia="3.1652800000000003e-05 2.7670499999999999e-05 1.34176e-05"/>
            <body name="right/caster_front_left_2_link" pos="-0.016 0 -0.040000000000000001" quat="0.70710700000000004 -0.70710700000000004 0 0">
              <inertial pos="0 0 0" quat="0.5 0.5 -0.5 0.5" mass="0.036769999999999997" diaginertia="1.2819999999999999e-05 7.5522100000000002e-06 7.5522100000000002e-06"/>
              <geom name="right//unnamed_geom_6" class="right/" size="0.025000000000000001"/>
            </body>
          </body>
          <body name="right/caster_back_right_1_link" pos="-0.17349999999999999 -0.10199999999999999 -0.033500000000000002">
            <inertial pos="-0.01108 3.0000000000000001e-05 -0.029999999999999999" quat="0.97157099999999996 0.000122007 -0.23672499999999999 -0.0032073800000000001" mass="0.10100000000000001" diaginertia="3.1652800000000003e-05 2.7670499999999999e-05 1.34176e-05"/>
            <body name="right/caster_back_right_2_link" pos="-0.016 0 -0.040000000000000001" quat="0.70710700000000004 -0.70710700000000004 0 0">
              <inertial pos="0 0 0" quat="0.5 0.5 -0.5 0.5" mass="0.036769999999999997" diaginertia="1.2819999999999999e-05 7.5522100000000002e-06 7.5522100000000002e-06"/>
              <geom name="right//unnamed_geom_7" class="right/" size="0.025000000000000001"/>
            </body>
          </body>
          <body name="right/caster_back_left_1_link" pos="-0.17349999999999999 0.10199999999999999 -0.033500000000000002">
            <inertial pos="-0.01108 3.0000000000000001e-05 -0.029999999999999999" quat="0.97157099999999996 0.000122007 -0.23672499999999999 -0.0032073800000000001" mass="0.10100000000000001" diaginertia="3.1652800000000003e-05 2.7670499999999999e-05 1.34176e-05"/>
            <body name="right/caster_back_left_2_link" pos="-0.016 0 -0.040000000000000001" quat="0.70710700000000004 -0.70710700000000004 0 0">
              <inertial pos="0 0 0" quat="0.5 0.5 -0.5 0.5" mass="0.036769999999999997" diaginertia="1.2819999999999999e-05 7.5522100000000002e-06 7.5522100000000002e-06"/>
              <geom name="right//unnamed_geom_8" class="right/" size="0.025000000000000001"/>
            </body>
          </body>
          <body name="right/torso_fixed_link" pos="-0.062 0 0.193">
            <inertial pos="0.02435 -0.00464 0.159" quat="0.71382100000000004 0.026797100000000001 0.028980499999999999 0.69921500000000003" mass="14.0136" diaginertia="0.40578399999999998 0.38533099999999998 0.075067200000000001"/>
            <geom name="right//unnamed_geom_9" class="right/" type="box" size="0.20000000000000001 0.125 0.02" pos="0.085000000000000006 0 0.02"/>
            <geom name="right//unnamed_geom_10" class="right/" type="box" size="0.125 0.125 0.050000000000000003" pos="0 0 0.050000000000000003"/>
            <body name="right/torso_lift_link" pos="0 0 0.59699999999999998">
              <inertial pos="0.043610000000000003 -0.00116 -0.17333999999999999" quat="0.56253600000000004 0.040011199999999997 -0.0036573899999999999 0.82579599999999997" mass="6.9319800000000003" diaginertia="0.25046499999999999 0.244703 0.089365200000000006"/>
              <joint name="right/torso_lift_joint" class="right/" type="slide" range="0 0.34999999999999998" actuatorfrcrange="-2000 2000" damping="1000"/>
              <geom name="right//unnamed_geom_11" class="right/" type="box" size="0.116949 0.13494 0.21513699999999999" pos="-0.0092468099999999994 -7.7016900000000005e-06 -0.22248499999999999" quat="0.99758199999999997 -0.00061557799999999998 -0.069487199999999999 -0.00127425"/>
              <geom name="right//unnamed_geom_12" class="right/" type="box" size="0.046807099999999997 0.047373499999999999 0.047393100000000001" pos="0.154139 0.014340800000000001 -0.211696" quat="0.542072 0.45404600000000001 -0.45404600000000001 0.542072"/>
              <geom name="right//unnamed_geom_13" class="right/" type="box" size="0.044097699999999997 0.065393800000000002 0.068530499999999994" pos="0.165516 -8.6558300000000001e-05 -0.051927399999999999" quat="0.0016158500000000001 0.55671099999999996 -0.0017147200000000001 0.83070299999999997"/>
              <body name="right/head_1_link" pos="0.182 0 0">
                <inertial pos="-0.0050800000000000003 0.0023700000000000001 0.072289999999999993" quat="0.68866899999999998 -0.097397899999999996 -0.10183399999999999 0.71125099999999997" mass="0.62219999999999998" diaginertia="0.00140223 0.0012196799999999999 0.00086108300000000001"/>
                <geom name="right//unnamed_geom_14" class="right/" type="box" size="0.0410465 0.066694199999999995 0.075786800000000001" pos="0.0077408599999999996 -3.85219e-08 0.088601600000000003" quat="0.69600300000000004 0.124816 0.124818 0.69600399999999996"/>
                <body name="right/head_2_link" pos="0.0050000000000000001 0 0.098000000000000004" quat="0.70710700000000004 0.70710700000000004 0 0">
                  <inertial pos="0.047 0.055419999999999997 0.00022000000000000001" quat="0.90645399999999998 0.000407618 -0.00183044 0.42230000000000001" mass="0.66122999999999998" diaginertia="0.0054399899999999996 0.0040410400000000001 0.00313197"/>
                  <geom name="right//unnamed_geom_15" class="right/" type="box" size="0.063167600000000004 0.086584900000000006 0.117256" pos="0.021933299999999999 0.048371699999999997 -4.26779e-05" quat="0.55655900000000003 3.0100600000000001e-05 -0.00013905100000000001 0.83080799999999999"/>
                  <body name="right/xtion_link" pos="0.090800000000000006 0.080000000000000002 0" quat="0.70710700000000004 -0.70710700000000004 0 0">
                    <inertial pos="-0.0093600000000000003 -3.0000000000000001e-05 -0.0027299999999999998" quat="0.67475099999999999 0.67475099999999999 -0.211449 0.211449" mass="0.21970000000000001" diaginertia="4.3103e-06 4.2555600000000001e-06 8.0270000000000003e-08"/>
                    <body name="right/xtion_optical_frame" quat="0.5 -0.5 0.5 -0.5">
                      <inertial pos="0 0 0" mass="0.001" diaginertia="1.0000000000000001e-05 1.0000000000000001e-05 1.0000000000000001e-05"/>
                    </body>
                    <body name="right/xtion_depth_frame" pos="0 0.047 0">
                      <inertial pos="0 0 0" mass="0.001" diaginertia="1.0000000000000001e-05 1.0000000000000001e-05 1.0000000000000001e-05"/>
                      <body name="right/xtion_depth_optical_frame" quat="0.5 -0.5 0.5 -0.5">
                        <inertial pos="0 0 0" mass="0.001" diaginertia="1.0000000000000001e-05 1.0000000000000001e-05 1.0000000000000001e-05"/>
                      </body>
                    </body>
                    <body name="right/xtion_rgb_frame" pos="0 0.021999999999999999 0">
                      <inertial pos="0 0 0" mass="0.001" diaginertia="1.0000000000000001e-05 1.0000000000000001e-05 1.0000000000000001e-05"/>
                      <body name="right/xtion_rgb_optical_frame" quat="0.5 -0.5 0.5 -0.5">
                        <inertial pos="0 0 0" mass="0.001" diaginertia="1.0000000000000001e-05 1.0000000000000001e-05 1.0000000000000001e-05"/>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
              <body name="right/arm_1_link" pos="0.15504999999999999 0.014 -0.151" quat="0.70710700000000004 0 0 -0.70710700000000004">
                <inertial pos="0.063989000000000004 0.022546 -0.014607999999999999" quat="0.33701100000000001 0.74540399999999996 0.166715 0.55045699999999997" mass="2.0830799999999998" diaginertia="0.010519300000000001 0.0085343899999999993 0.0019859500000000002"/>
                <joint name="right/arm_1_joint" class="right/" range="0 2.7488899999999998" actuatorfrcrange="-39 39" damping="1" frictionloss="1"/>
                <geom name="right//unnamed_geom_16" class="right/" type="capsule" size="0.038508500000000001 0.090098200000000003" pos="0.074014399999999994 0.0273377 -0.0122177" quat="-0.127189 0.79251099999999997 0.146088 0.57828000000000002"/>
                <body name="right/arm_2_link" pos="0.125 0.016500000000000001 -0.031" quat="0.70710700000000004 0.70710700000000004 0 0">
                  <inertial pos="0.035263999999999997 0.00032699999999999998 0.008489" quat="-0.079601099999999994 0.659053 -0.067519300000000004 0.74481799999999998" mass="1.7925" diaginertia="0.0048332599999999998 0.0047024199999999997 0.00163532"/>
                  <joint name="right/arm_2_joint" class="right/" range="-1.5708 1.09083" actuatorfrcrange="-39 39" damping="1" frictionloss="1"/>
                  <geom name="right//unnamed_geom_17" class="right/" type="capsule" size="0.042926800000000001 0.040458599999999997" pos="0.0229205 7.2538000000000002e-05 0.0077667700000000001" quat="0.0055514900000000001 0.83692500000000003 0.0083592700000000002 0.54722599999999999"/>
                  <body name="right/arm_3_link" pos="0.089499999999999996 0 0.0015" quat="0.5 -0.5 -0.5 0.5">
                    <inertial pos="-0.0079559999999999995 0.0053680000000000004 -0.13632" quat="0.51589099999999999 -0.051661600000000002 0.00075692200000000004 0.85509500000000005" mass="2.2758600000000002" diaginertia="0.018716699999999999 0.018183499999999998 0.00260385"/>
                    <joint name="right/arm_3_joint" class="right/" range="-3.5342899999999999 1.5708" actuatorfrcrange="-17.859999999999999 17.859999999999999" damping="1" frictionloss="1"/>
                    <geom name="right//unnamed_geom_18" class="right/" type="capsule" size="0.046527899999999997 0.10552599999999999" pos="-0.0086485099999999999 0.0054021599999999996 -0.12562699999999999" quat="0.84130099999999997 0.053328599999999997 0.014056000000000001 0.53774599999999995"/>
                    <body name="right/arm_4_link" pos="-0.02 -0.027 -0.222" quat="0.5 -0.5 -0.5 -0.5">
                      <inertial pos="-0.095658000000000007 0.014666 0.018133" quat="0.16997200000000001 0.62042600000000003 0.207646 0.73692899999999995" mass="1.89279" diaginertia="0.012493499999999999 0.011658699999999999 0.0022368000000000002"/>
                      <joint name="right/arm_4_joint" class="right/" range="-0.39269900000000002 2.3561899999999998" actuatorfrcrange="-17.859999999999999 17.859999999999999" damping="1" frictionloss="1"/>
                      <geom name="right//unnamed_geom_19" class="right/" type="capsule" size="0.046595999999999999 0.086534299999999995" pos="-0.076798500000000006 0.0112132 0.021327599999999999" quat="-0.094120700000000002 0.71919699999999998 -0.17921699999999999 0.66466400000000003"/>
                      <body name="right/arm_5_link" pos="-0.16200000000000001 0.02 0.027" quat="0.70710700000000004 0 -0.70710700000000004 0">
                        <inertial pos="3.0000000000000001e-05 -0.00027999999999999998 0.078310000000000005" quat="0.999919 -0.0078668799999999997 0.0059316100000000004 0.0079983599999999995" mass="1.0742400000000001" diaginertia="0.0016802 0.0016032799999999999 0.00040352299999999998"/>
                        <joint name="right/arm_5_joint" class="right/" range="-2.0943999999999998 2.0943999999999998" actuatorfrcrange="-3 3" damping="1" frictionloss="1"/>
                        <geom name="right//unnamed_geom_20" class="right/" type="capsule" size="0.047291699999999999 0.057630399999999998" pos="-0.000112046 6.4055799999999997e-05 0.089238700000000004" quat="0.99999800000000005 -2.8241900000000001e-05 0.001418 -0.0016112800000000001"/>
                        <body name="right/arm_6_link" pos="0 0 0.14999999999999999" quat="0.5 -0.5 -0.5 -0.5">
                          <inertial pos="0.0053099999999999996 0.00021000000000000001 2.0000000000000002e-05" quat="0 0.70710700000000004 0 0.70710700000000004" mass="0.28721999999999998" diaginertia="0.000126 0.000106 5.8999999999999998e-05"/>
                          <joint name="right/arm_6_joint" class="right/" range="-1.4137200000000001 1.4137200000000001" actuatorfrcrange="-6.5999999999999996 6.5999999999999996" damping="1" frictionloss="1"/>
                          <geom name="right//unnamed_geom_21" class="right/" type="capsule" size="0.024182100000000002 0.026660799999999998" pos="0.0049899200000000001 -0.00018204399999999999 6.8586599999999998e-05" quat="0.0141651 0.70501899999999995 -0.0141625 0.70890500000000001"/>
                          <body name="right/arm_7_link" quat="0.5 0.5 0.5 0.5">
                            <inertial pos="0.00011 -0.00034000000000000002 0.024049999999999998" mass="0.05935" diaginertia="1.4e-05 1.4e-05 3.9999999999999998e-06"/>
                            <joint name="right/arm_7_joint" class="right/" range="-2.0943999999999998 2.0943999999999998" actuatorfrcrange="-6.5999999999999996 6.5999999999999996" damping="1" frictionloss="1"/>
                            <body name="right/arm_tool_link" pos="0 0 0.045999999999999999" quat="-0.5 0.5 0.5 0.5">
                              <inertial pos="0 0 0" mass="0.10000000000000001" diaginertia="3.9999999999999998e-06 3.9999999999999998e-06 3.9999999999999998e-06"/>
                              <geom name="right//unnamed_geom_22" class="right/" type="cylinder" size="0.0050000000000000001 0.0025000000000000001" pos="0.001 0 0" quat="0.70710700000000004 0 0.70710700000000004 0"/>
                              <body name="right/wrist_ft_link" pos="0.0078499999999999993 0 0" quat="0.5 0.5 0.5 0.5">
                                <inertial pos="0 0 0" mass="0.10000000000000001" diaginertia="3.9999999999999998e-06 3.9999999999999998e-06 3.9999999999999998e-06"/>
                                <geom name="right//unnamed_geom_23" class="right/" type="cylinder" size="0.022499999999999999 0.0078499999999999993"/>
                                <site name="right/wrist_ft_link" class="right/" group="5"/>
                                <body name="right/wrist_ft_tool_link" pos="0 0 0.012725" quat="0.5 -0.5 -0.5 -0.5">
                                  <inertial pos="0 0 0" mass="0.10000000000000001" diaginertia="3.9999999999999998e-06 3.9999999999999998e-06 3.9999999999999998e-06"/>
                                  <geom name="right//unnamed_geom_24" class="right/" type="cylinder" size="0.025000000000000001 0.004875" quat="0.70710700000000004 0 0.70710700000000004 0"/>
                                  <body name="right/hand_tool_link">
                                    <inertial pos="0 0 0" mass="0.0001" diaginertia="1.0000000000000001e-05 1.0000000000000001e-05 1.0000000000000001e-05"/>
                                  </body>
                                  <body name="right/hand_palm_link">
                                    <inertial pos="0.064100000000000004 -0.0022000000000000001 0.0020999999999999999" quat="0.47904200000000002 0.52557399999999999 0.49539800000000001 0.49886999999999998" mass="0.40000000000000002" diaginertia="0.00081235699999999999 0.00065612400000000001 0.00030438999999999998"/>
                                    <body name="right/hand_thumb_link">
                                      <inertial pos="0 0 0" mass="0.050000000000000003" diaginertia="0.001 0.001 0.001"/>
                                    </body>
                                    <body name="right/hand_index_link">
                                      <inertial pos="0 0 0" mass="0.050000000000000003" diaginertia="0.001 0.001 0.001"/>
                                    </body>
                                    <body name="right/hand_mrl_link">
                                      <inertial pos="0 0 0" mass="0.050000000000000003" diaginertia="0.001 0.001 0.001"/>
                                    </body>
                                    <body name="right/hand_thumb_abd_link" pos="0.0901 0.0134 0.037999999999999999" quat="0.843391 0 -0.5373 0">
                                      <inertial pos="-0.0132 0.0037000000000000002 -0.0016999999999999999" mass="0.014" diaginertia="0.001 0.001 0.001"/>
                                      <body name="right/hand_thumb_virtual_1_link" pos="0.022499999999999999 0.0030000000000000001 0" quat="0.84075599999999995 -0.54141499999999998 0 0">
                                        <inertial pos="0.0064999999999999997 0 0" mass="0.01" diaginertia="0.001 0.001 0.001"/>
                                        <body name="right/hand_thumb_flex_1_link" pos="0.012999999999999999 0 0">
                                          <inertial pos="0.0047000000000000002 0.0030999999999999999 0" mass="0.0089999999999999993" diaginertia="0.001 0.001 0.001"/>
                                          <body name="right/hand_thumb_virtual_2_link" pos="0.0089999999999999993 0 0">
                                            <inertial pos="0.0064999999999999997 0 0" mass="0.01" diaginertia="0.001 0.001 0.001"/>
                                            <body name="right/hand_thumb_flex_2_link" pos="0.012999999999999999 0 0">
                                              <inertial pos="0.0095999999999999992 0.0030000000000000001 0" mass="0.014999999999999999" diaginertia="0.001 0.001 0.001"/>
                                            </body>
                                          </body>
                                        </body>
                                      </body>
                                    </body>
                                    <body name="right/hand_index_abd_link" pos="0.1265 0.0041999999999999997 0.026499999999999999" quat="0.68301299999999998 -0.68301299999999998 -0.18301300000000001 -0.18301300000000001">
                                      <inertial pos="-0.0018 0 0.0028" mass="0.017999999999999999" diaginertia="0.001 0.001 0.001"/>
                                      <body name="right/hand_index_virtual_1_link" pos="0.0089999999999999993 0 0" quat="0.70710700000000004 0.70710700000000004 0 0">
                                        <inertial pos="0.0064999999999999997 0 0" mass="0.01" diaginertia="0.001 0.001 0.001"/>
                                        <body name="right/hand_index_flex_1_link" pos="0.012999999999999999 0 0">
                                          <inertial pos="0.0047000000000000002 0.0030999999999999999 0" mass="0.0089999999999999993" diaginertia="0.001 0.001 0.001"/>
                                          <body name="right/hand_index_virtual_2_link" pos="0.0089999999999999993 0 0">
                                            <inertial pos="0.0064999999999999997 0 0" mass="0.01" diaginertia="0.001 0.001 0.001"/>
                                            <body name="right/hand_index_flex_2_link" pos="0.012999999999999999 0 0">
                                              <inertial pos="0.0047000000000000002 0.0030999999999999999 0" mass="0.0089999999999999993" diaginertia="0.001 0.001 0.001"/>
                                              <body name="right/hand_index_virtual_3_link" pos="0.0089999999999999993 0 0">
                                                <inertial pos="0.0064999999999999997 0 0" mass="0.01" diaginertia="0.001 0.001 0.001"/>
                                                <body name="right/hand_index_flex_3_link" pos="0.012999999999999999 0 0">
                                                  <inertial pos="0.0095999999999999992 0.0030000000000000001 0" mass="0.014999999999999999" diaginertia="0.001 0.001 0.001"/>
                                                </body>
                                              </body>
                                            </body>
                                          </body>
                                        </body>
                                      </body>
                                    </body>
                                    <body name="right/hand_middle_abd_link" pos="0.13350000000000001 0.0041999999999999997 0.0070000000000000001" quat="0.70710700000000004 -0.70710700000000004 0 0">
                                      <inertial pos="-0.0018 0 0.0028" mass="0.017999999999999999" diaginertia="0.001 0.001 0.001"/>
                                      <body name="right/hand_middle_virtual_1_link" pos="0.0089999999999999993 0 0" quat="0.70710700000000004 0.70710700000000004 0 0">
                                        <inertial pos="0.0064999999999999997 0 0" mass="0.01" diaginertia="0.001 0.001 0.001"/>
                                        <body name="right/hand_middle_flex_1_link" pos="0.012999999999999999 0 0">
                                          <inertial pos="0.0047000000000000002 0.0030999999999999999 0" mass="0.0089999999999999993" diaginertia="0.001 0.001 0.001"/>
                                          <body name="right/hand_middle_virtual_2_link" pos="0.0089999999999999993 0 0">
                                            <inertial pos="0.0064999999999999997 0 0" mass="0.01" diaginertia="0.001 0.001 0.001"/>
                                            <body name="right/hand_middle_flex_2_link" pos="0.012999999999999999 0 0">
                                              <inertial pos="0.0047000000000000002 0.0030999999999999999 0" mass="0.0089999999999999993" diaginertia="0.001 0.001 0.001"/>
                                              <body name="right/hand_middle_virtual_3_link" pos="0.0089999999999999993 0 0">
                                                <inertial pos="0.0064999999999999997 0 0" mass="0.01" diaginertia="0.001 0.001 0.001"/>
                                                <body name="right/hand_middle_flex_3_link" pos="0.012999999999999999 0 0">
                                                  <inertial pos="0.0095999999999999992 0.0030000000000000001 0" mass="0.014999999999999999" diaginertia="0.001 0.001 0.001"/>
                                                </body>
                                              </body>
                                            </body>
                                          </body>
                                        </body>
                                      </body>
                                    </body>
                                    <body name="right/hand_ring_abd_link" pos="0.1265 0.0041999999999999997 -0.012500000000000001" quat="0.70105700000000004 -0.70105700000000004 0.092296000000000003 0.092296000000000003">
                                      <inertial pos="-0.0018 0 0.0028" mass="0.017999999999999999" diaginertia="0.001 0.001 0.001"/>
                                      <body name="right/hand_ring_virtual_1_link" pos="0.0089999999999999993 0 0" quat="0.70710700000000004 0.70710700000000004 0 0">
                                        <inertial pos="0.0064999999999999997 0 0" mass="0.01" diaginertia="0.001 0.001 0.001"/>
                                        <body name="right/hand_ring_flex_1_link" pos="0.012999999999999999 0 0">
                                          <inertial pos="0.0047000000000000002 0.0030999999999999999 0" mass="0.0089999999999999993" diaginertia="0.001 0.001 0.001"/>
                                          <body name="right/hand_ring_virtual_2_link" pos="0.0089999999999999993 0 0">
                                            <inertial pos="0.0064999999999999997 0 0" mass="0.01" diaginertia="0.001 0.001 0.001"/>
                                            <body name="right/hand_ring_flex_2_link" pos="0.012999999999999999 0 0">
                                              <inertial pos="0.0047000000000000002 0.0030999999999999999 0" mass="0.0089999999999999993" diaginertia="0.001 0.001 0.001"/>
                                              <body name="right/hand_ring_virtual_3_link" pos="0.0089999999999999993 0 0">
                                                <inertial pos="0.0064999999999999997 0 0" mass="0.01" diaginertia="0.001 0.001 0.001"/>
                                                <body name="right/hand_ring_flex_3_link" pos="0.012999999999999999 0 0">
                                                  <inertial pos="0.0095999999999999992 0.0030000000000000001 0" mass="0.014999999999999999" diaginertia="0.001 0.001 0.001"/>
                                                </body>
                                              </body>
                                            </body>
                                          </body>
                                        </body>
                                      </body>
                                    </body>
                                    <body name="right/hand_little_abd_link" pos="0.11650000000000001 0.0041999999999999997 -0.032000000000000001" quat="0.68301299999999998 -0.68301299999999998 0.18301300000000001 0.18301300000000001">
                                      <inertial pos="-0.0018 0 0.0028" mass="0.017999999999999999" diaginertia="0.001 0.001 0.001"/>
                                      <body name="right/hand_little_virtual_1_link" pos="0.0089999999999999993 0 0" quat="0.70710700000000004 0.70710700000000004 0 0">
                                        <inertial pos="0.0064999999999999997 0 0" mass="0.01" diaginertia="0.001 0.001 0.001"/>
                                        <body name="right/hand_little_flex_1_link" pos="0.012999999999999999 0 0">
                                          <inertial pos="0.0047000000000000002 0.0030999999999999999 0" mass="0.0089999999999999993" diaginertia="0.001 0.001 0.001"/>
                                          <body name="right/hand_little_virtual_2_link" pos="0.0089999999999999993 0 0">
                                            <inertial pos="0.0064999999999999997 0 0" mass="0.01" diaginertia="0.001 0.001 0.001"/>
                                            <body name="right/hand_little_flex_2_link" pos="0.012999999999999999 0 0">
                                              <inertial pos="0.0047000000000000002 0.0030999999999999999 0" mass="0.0089999999999999993" diaginertia="0.001 0.001 0.001"/>
                                              <body name="right/hand_little_virtual_3_link" pos="0.0089999999999999993 0 0">
                                                <inertial pos="0.0064999999999999997 0 0" mass="0.01" diaginertia="0.001 0.001 0.001"/>
                                                <body name="right/hand_little_flex_3_link" pos="0.012999999999999999 0 0">
                                                  <inertial pos="0.0095999999999999992 0.0030000000000000001 0" mass="0.014999999999999999" diaginertia="0.001 0.001 0.001"/>
                                                </body>
                                              </body>
                                            </body>
                                          </body>
                                        </body>
                                      </body>
                                    </body>
                                    <body name="right/hand_grasping_frame" pos="0.13 0.02 0">
                                      <inertial pos="0 0 0" mass="0" diaginertia="0 0 0"/>
                                      <site name="right/hand_grasping_frame" class="right/" group="5"/>
                                    </body>
                                  </body>
                                  <body name="right/hand_safety_box" pos="0.10000000000000001 0.02 0.02">
                                    <inertial pos="0 0 0" mass="0.0001" diaginertia="0.0001 0.0001 0.0001"/>
                                    <geom name="right//unnamed_geom_25" class="right/" type="box" size="0.10000000000000001 0.057500000000000002 0.089999999999999997"/>
                                  </body>
                                </body>
                              </body>
                            </body>
                          </body>
                        </body>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
          <body name="right/torso_fixed_column_link" pos="-0.062 0 0.19500000000000001">
            <inertial pos="0 0 0" mass="0.01" diaginertia="9.9999999999999995e-07 9.9999999999999995e-07 9.9999999999999995e-07"/>
            <geom name="right//unnamed_geom_26" class="right/" type="box" size="0.115 0.115 0.27500000000000002" pos="0 0 0.27500000000000002"/>
          </body>
        </body>
        <body name="right/base_cover_link" pos="0 0 0.13">
          <inertial pos="0.22414000000000001 2.0000000000000002e-05 0.046809999999999997" quat="0.00049531399999999995 0.70682400000000001 -0.00044217099999999999 0.70738900000000005" mass="0.25821" diaginertia="0.00038497100000000001 0.00028335099999999999 0.000237192"/>
        </body>
        <body name="right/rgbd_laser_link" pos="-0.90000000000000002 0 0">
          <inertial pos="0 0 0" mass="0.0001" diaginertia="0.0001 0.0001 0.0001"/>
        </body>
      </body>
    </body>
    <geom name="table" class="/" type="box" group="0" size="0.59999999999999998 0.34999999999999998 0.36499999999999999" pos="0 0 0.36499999999999999"/>
  </worldbody>
</mujoco>
