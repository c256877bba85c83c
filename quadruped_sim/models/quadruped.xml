<!-- The quadruped of the Move tasks (walk 0.5 m/s, run 5 m/s), written from the figures of the
     DeepMind control suite's quadruped (see shared/reference/quadruped_move.md).
     Torso frame: +x forward, +y left, +z up. Angles in degrees (MuJoCo's compiler default).
     The environment resizes the floor to 20 x the desired speed after loading.
     quadruped_sim/urdf/quadruped.urdf describes the same robot; test_model_consistency keeps the two equal. -->
<mujoco model="quadruped">
  <compiler angle="degree"/>

  <!-- MuJoCo defaults otherwise: Euler, Newton, 100 iterations, tolerance 1e-8, pyramidal cone. -->
  <option timestep="0.005"/>

  <default>
    <geom solimp="0.9 0.99 0.003" solref="0.01 1"/>
    <default class="body">
      <geom type="capsule" condim="1" density="500" rgba="0.7 0.5 0.3 1"/>
      <joint type="hinge" damping="30" armature="0.01" limited="true" solimplimit="0 0.99 0.01"/>
      <default class="yaw">
        <joint axis="0 0 1" range="-50 50"/>
      </default>
      <default class="pitch">
        <joint axis="0 1 0" range="-20 60"/>
      </default>
      <default class="knee">
        <joint axis="0 1 0" range="-60 50"/>
      </default>
      <default class="ankle">
        <joint axis="0 1 0" range="-45 55"/>
      </default>
      <default class="thigh">
        <geom size="0.08" fromto="0 0 0 0.3 0 0.11"/>
      </default>
      <default class="shin">
        <geom size="0.065" fromto="0 0 0 0.25 0 -0.25"/>
      </default>
      <default class="foot">
        <geom size="0.055" fromto="0 0 0 0 0 -0.25"/>
      </default>
      <default class="toe">
        <geom type="sphere" size="0.08" friction="1.5" rgba="0.7 0.4 0.2 1"/>
        <site type="sphere" size="0.084" group="4"/>
      </default>
      <!-- The eyes collide like every other geom (the suite's contype/conaffinity 1): with the floor
           when the robot lies on its face, and with the shins. -->
      <default class="eye">
        <geom type="cylinder" size="0.05" mass="0" group="1" rgba="1 1 1 1"/>
      </default>
    </default>
    <!-- Filtered position servos: force = 1000 act - 1000 length, act' = (ctrl - act) / 0.1. -->
    <default class="servo">
      <general dyntype="filter" dynprm="0.1" gaintype="fixed" gainprm="1000" biastype="affine"
               biasprm="0 -1000 0" ctrllimited="true"/>
      <default class="yaw_servo">
        <general ctrlrange="-1 1"/>
      </default>
      <default class="lift_servo">
        <general ctrlrange="-1 1.1"/>
      </default>
      <default class="extend_servo">
        <general ctrlrange="-0.8 0.8"/>
      </default>
    </default>
  </default>

  <worldbody>
    <light name="light" pos="0 0 5" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="10 10 0.5" condim="3" rgba="0.3 0.4 0.5 1"/>

    <body name="torso" childclass="body" pos="0 0 0.57">
      <freejoint name="root"/>
      <geom name="torso" type="ellipsoid" size="0.3 0.27 0.2" density="1000"/>
      <geom name="eye_left" class="eye" fromto="0.1 0.07 0.12 0.31 0.07 0.08"/>
      <geom name="eye_right" class="eye" fromto="0.1 -0.07 0.12 0.31 -0.07 0.08"/>
      <site name="torso" size="0.05" group="4"/>

      <body name="hip_front_left" pos="0.2 0.2 0" euler="0 0 45">
        <joint name="yaw_front_left" class="yaw"/>
        <joint name="pitch_front_left" class="pitch"/>
        <geom name="thigh_front_left" class="thigh"/>
        <body name="knee_front_left" pos="0.3 0 0.11">
          <joint name="knee_front_left" class="knee"/>
          <geom name="shin_front_left" class="shin"/>
          <body name="ankle_front_left" pos="0.25 0 -0.25">
            <joint name="ankle_front_left" class="ankle"/>
            <geom name="foot_front_left" class="foot"/>
            <body name="toe_front_left" pos="0 0 -0.3">
              <geom name="toe_front_left" class="toe"/>
              <site name="toe_front_left" class="toe"/>
            </body>
          </body>
        </body>
      </body>

      <body name="hip_front_right" pos="0.2 -0.2 0" euler="0 0 -45">
        <joint name="yaw_front_right" class="yaw"/>
        <joint name="pitch_front_right" class="pitch"/>
        <geom name="thigh_front_right" class="thigh"/>
        <body name="knee_front_right" pos="0.3 0 0.11">
          <joint name="knee_front_right" class="knee"/>
          <geom name="shin_front_right" class="shin"/>
          <body name="ankle_front_right" pos="0.25 0 -0.25">
            <joint name="ankle_front_right" class="ankle"/>
            <geom name="foot_front_right" class="foot"/>
            <body name="toe_front_right" pos="0 0 -0.3">
              <geom name="toe_front_right" class="toe"/>
              <site name="toe_front_right" class="toe"/>
            </body>
          </body>
        </body>
      </body>

      <body name="hip_back_right" pos="-0.2 -0.2 0" euler="0 0 -135">
        <joint name="yaw_back_right" class="yaw"/>
        <joint name="pitch_back_right" class="pitch"/>
        <geom name="thigh_back_right" class="thigh"/>
        <body name="knee_back_right" pos="0.3 0 0.11">
          <joint name="knee_back_right" class="knee"/>
          <geom name="shin_back_right" class="shin"/>
          <body name="ankle_back_right" pos="0.25 0 -0.25">
            <joint name="ankle_back_right" class="ankle"/>
            <geom name="foot_back_right" class="foot"/>
            <body name="toe_back_right" pos="0 0 -0.3">
              <geom name="toe_back_right" class="toe"/>
              <site name="toe_back_right" class="toe"/>
            </body>
          </body>
        </body>
      </body>

      <body name="hip_back_left" pos="-0.2 0.2 0" euler="0 0 135">
        <joint name="yaw_back_left" class="yaw"/>
        <joint name="pitch_back_left" class="pitch"/>
        <geom name="thigh_back_left" class="thigh"/>
        <body name="knee_back_left" pos="0.3 0 0.11">
          <joint name="knee_back_left" class="knee"/>
          <geom name="shin_back_left" class="shin"/>
          <body name="ankle_back_left" pos="0.25 0 -0.25">
            <joint name="ankle_back_left" class="ankle"/>
            <geom name="foot_back_left" class="foot"/>
            <body name="toe_back_left" pos="0 0 -0.3">
              <geom name="toe_back_left" class="toe"/>
              <site name="toe_back_left" class="toe"/>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <!-- Per leg: the pitch/knee/ankle chain is softly held at zero total bend (coupling), and the
       servos act on the two remaining combinations (lift, extend). -->
  <tendon>
    <fixed name="coupling_front_left">
      <joint joint="pitch_front_left" coef="0.333"/>
      <joint joint="knee_front_left" coef="0.333"/>
      <joint joint="ankle_front_left" coef="0.333"/>
    </fixed>
    <fixed name="lift_front_left">
      <joint joint="pitch_front_left" coef="0.5"/>
      <joint joint="ankle_front_left" coef="-0.5"/>
    </fixed>
    <fixed name="extend_front_left">
      <joint joint="pitch_front_left" coef="0.25"/>
      <joint joint="knee_front_left" coef="-0.5"/>
      <joint joint="ankle_front_left" coef="0.25"/>
    </fixed>

    <fixed name="coupling_front_right">
      <joint joint="pitch_front_right" coef="0.333"/>
      <joint joint="knee_front_right" coef="0.333"/>
      <joint joint="ankle_front_right" coef="0.333"/>
    </fixed>
    <fixed name="lift_front_right">
      <joint joint="pitch_front_right" coef="0.5"/>
      <joint joint="ankle_front_right" coef="-0.5"/>
    </fixed>
    <fixed name="extend_front_right">
      <joint joint="pitch_front_right" coef="0.25"/>
      <joint joint="knee_front_right" coef="-0.5"/>
      <joint joint="ankle_front_right" coef="0.25"/>
    </fixed>

    <fixed name="coupling_back_right">
      <joint joint="pitch_back_right" coef="0.333"/>
      <joint joint="knee_back_right" coef="0.333"/>
      <joint joint="ankle_back_right" coef="0.333"/>
    </fixed>
    <fixed name="lift_back_right">
      <joint joint="pitch_back_right" coef="0.5"/>
      <joint joint="ankle_back_right" coef="-0.5"/>
    </fixed>
    <fixed name="extend_back_right">
      <joint joint="pitch_back_right" coef="0.25"/>
      <joint joint="knee_back_right" coef="-0.5"/>
      <joint joint="ankle_back_right" coef="0.25"/>
    </fixed>

    <fixed name="coupling_back_left">
      <joint joint="pitch_back_left" coef="0.333"/>
      <joint joint="knee_back_left" coef="0.333"/>
      <joint joint="ankle_back_left" coef="0.333"/>
    </fixed>
    <fixed name="lift_back_left">
      <joint joint="pitch_back_left" coef="0.5"/>
      <joint joint="ankle_back_left" coef="-0.5"/>
    </fixed>
    <fixed name="extend_back_left">
      <joint joint="pitch_back_left" coef="0.25"/>
      <joint joint="knee_back_left" coef="-0.5"/>
      <joint joint="ankle_back_left" coef="0.25"/>
    </fixed>
  </tendon>

  <equality>
    <tendon name="coupling_front_left" tendon1="coupling_front_left" solimp="0.95 0.99 0.01" solref="0.005 0.5"/>
    <tendon name="coupling_front_right" tendon1="coupling_front_right" solimp="0.95 0.99 0.01" solref="0.005 0.5"/>
    <tendon name="coupling_back_right" tendon1="coupling_back_right" solimp="0.95 0.99 0.01" solref="0.005 0.5"/>
    <tendon name="coupling_back_left" tendon1="coupling_back_left" solimp="0.95 0.99 0.01" solref="0.005 0.5"/>
  </equality>

  <!-- Action order: per leg [yaw, lift, extend], legs front_left, front_right, back_right, back_left. -->
  <actuator>
    <general name="yaw_front_left" class="yaw_servo" joint="yaw_front_left"/>
    <general name="lift_front_left" class="lift_servo" tendon="lift_front_left"/>
    <general name="extend_front_left" class="extend_servo" tendon="extend_front_left"/>
    <general name="yaw_front_right" class="yaw_servo" joint="yaw_front_right"/>
    <general name="lift_front_right" class="lift_servo" tendon="lift_front_right"/>
    <general name="extend_front_right" class="extend_servo" tendon="extend_front_right"/>
    <general name="yaw_back_right" class="yaw_servo" joint="yaw_back_right"/>
    <general name="lift_back_right" class="lift_servo" tendon="lift_back_right"/>
    <general name="extend_back_right" class="extend_servo" tendon="extend_back_right"/>
    <general name="yaw_back_left" class="yaw_servo" joint="yaw_back_left"/>
    <general name="lift_back_left" class="lift_servo" tendon="lift_back_left"/>
    <general name="extend_back_left" class="extend_servo" tendon="extend_back_left"/>
  </actuator>

  <!-- Observation order: velocimeter, accelerometer, gyro at the torso site; toe forces then toe torques. -->
  <sensor>
    <velocimeter name="velocimeter" site="torso"/>
    <accelerometer name="accelerometer" site="torso"/>
    <gyro name="gyro" site="torso"/>
    <force name="toe_force_front_left" site="toe_front_left"/>
    <force name="toe_force_front_right" site="toe_front_right"/>
    <force name="toe_force_back_right" site="toe_back_right"/>
    <force name="toe_force_back_left" site="toe_back_left"/>
    <torque name="toe_torque_front_left" site="toe_front_left"/>
    <torque name="toe_torque_front_right" site="toe_front_right"/>
    <torque name="toe_torque_back_right" site="toe_back_right"/>
    <torque name="toe_torque_back_left" site="toe_back_left"/>
  </sensor>
</mujoco>
