<?xml version="1.0"?>
<!--
  redcrl n_z autopilot, run by JSBSim at every physics step (inside FGFCS, ahead of the
  aircraft's own flight_control). Python writes the gains (nzap/gain/*) and the targets at
  each reset and nzap/nz-cmd-g once per decision; see redcrl_jsbsim/flight/autopilot.py.
  While nzap/engage is 0 (during trim) every output passes its current value through and
  every integrator is held at zero, so trimming is unaffected.

  Structure: the steering command n_z (horizontal load factor, g, + = right) and the
  altitude hold's vertical correction dv (g) define the lift vector of the turn:
  bank = atan2(n_z, 1 + dv), normal load factor = sqrt(n_z^2 + (1 + dv)^2), which is
  atan(n_z) and sqrt(1 + n_z^2) in level flight. Altitude and turn are thereby decoupled.

  Windup switches feed the pid triggers: -1 resets the integrator (disengaged), 1 holds it
  (output saturated at the previous step), 0 integrates.
  Units: SI inside (m, m/s, rad, g); JSBSim feet are converted at the inputs.
-->
<system name="redcrl-nz-autopilot">
  <!-- the input properties (nzap/engage, nzap/nz-cmd-g, targets, nzap/gain/*) are declared
       here at staging time from autopilot.INPUT_PROPERTIES -->

  <channel name="nzap-sensors">
    <pure_gain name="nzap/alt-m">
      <input>position/h-sl-ft</input>
      <gain>0.3048</gain>
    </pure_gain>
    <pure_gain name="nzap/vs-mps">
      <input>velocities/h-dot-fps</input>
      <gain>0.3048</gain>
    </pure_gain>
    <pure_gain name="nzap/tas-mps">
      <input>velocities/vt-fps</input>
      <gain>0.3048</gain>
    </pure_gain>
    <!-- 1/cos(bank), bounded -->
    <fcs_function name="nzap/inv-cos-bank">
      <function>
        <quotient>
          <value>1.0</value>
          <max>
            <cos><property>attitude/phi-rad</property></cos>
            <property>nzap/gain/cos-bank-min</property>
          </max>
        </quotient>
      </function>
    </fcs_function>
    <!-- achieved steering load factor: the horizontal specific force to the right of the
         heading, Nz sin(bank) + Ny cos(bank) (lift and side force); it turns the flight path -->
    <fcs_function name="nzap/nz-turn-g">
      <function>
        <sum>
          <product>
            <property>accelerations/Nz</property>
            <sin><property>attitude/phi-rad</property></sin>
          </product>
          <product>
            <property>accelerations/Ny</property>
            <cos><property>attitude/phi-rad</property></cos>
          </product>
        </sum>
      </function>
    </fcs_function>
  </channel>

  <channel name="nzap-altitude">
    <fcs_function name="nzap/vs-cmd-mps">
      <function>
        <product>
          <property>nzap/gain/k-alt</property>
          <difference>
            <property>nzap/alt-target-m</property>
            <property>nzap/alt-m</property>
          </difference>
        </product>
      </function>
      <clipto>
        <min>-nzap/gain/vs-max-mps</min>
        <max>nzap/gain/vs-max-mps</max>
      </clipto>
    </fcs_function>
    <!-- speed protection: below (target - margin) airspeed the vertical-speed command gives way, so a
         downdraft the engine cannot climb out of costs height instead of a stall (gain 0: off) -->
    <fcs_function name="nzap/vs-cmd-protected-mps">
      <function>
        <difference>
          <property>nzap/vs-cmd-mps</property>
          <product>
            <property>nzap/gain/k-speed-protect</property>
            <max>
              <value>0.0</value>
              <difference>
                <difference>
                  <property>nzap/tas-target-mps</property>
                  <property>nzap/gain/speed-protect-margin-mps</property>
                </difference>
                <property>nzap/tas-mps</property>
              </difference>
            </max>
          </product>
        </difference>
      </function>
      <clipto>
        <min>-nzap/gain/vs-max-mps</min>
        <max>nzap/gain/vs-max-mps</max>
      </clipto>
    </fcs_function>
    <summer name="nzap/vs-error-mps">
      <input>nzap/vs-cmd-protected-mps</input>
      <input>-nzap/vs-mps</input>
    </summer>
    <fcs_function name="nzap/dv-abs">
      <function><abs><property>nzap/dv-g</property></abs></function>
    </fcs_function>
    <switch name="nzap/dv-windup">
      <default value="0"/>
      <test value="-1">nzap/engage lt 0.5</test>
      <test value="1">nzap/dv-abs ge nzap/gain/dn-max-g</test>
    </switch>
    <!-- vertical load-factor correction dv -->
    <pid name="nzap/dv-g">
      <input>nzap/vs-error-mps</input>
      <kp>nzap/gain/kp-vs</kp>
      <ki>nzap/gain/ki-vs</ki>
      <kd>0.0</kd>
      <trigger>nzap/dv-windup</trigger>
      <clipto>
        <min>-nzap/gain/dn-max-g</min>
        <max>nzap/gain/dn-max-g</max>
      </clipto>
    </pid>
    <summer name="nzap/lift-vertical-g">
      <input>nzap/dv-g</input>
      <bias>1.0</bias>
    </summer>
  </channel>

  <channel name="nzap-turn">
    <!-- prefilter: bank and load factor follow the smoothed command -->
    <lag_filter name="nzap/nz-cmd-filtered-g">
      <input>nzap/nz-cmd-g</input>
      <c1>nzap/gain/prefilter-c1</c1>
    </lag_filter>
    <summer name="nzap/nz-turn-error-g">
      <input>nzap/nz-cmd-filtered-g</input>
      <input>-nzap/nz-turn-g</input>
    </summer>
    <!-- slow turn trim: integrates the turn error only once the bank has been captured, so
         side force and thrust do not bias the turn rate -->
    <fcs_function name="nzap/bank-error-abs-rad">
      <function>
        <abs>
          <difference>
            <property>nzap/bank-cmd-rad</property>
            <property>attitude/phi-rad</property>
          </difference>
        </abs>
      </function>
    </fcs_function>
    <switch name="nzap/turn-trim-windup">
      <default value="0"/>
      <test value="-1">nzap/engage lt 0.5</test>
      <test value="1">nzap/bank-error-abs-rad gt nzap/gain/turn-trim-gate-rad</test>
    </switch>
    <pid name="nzap/turn-trim-g">
      <input>nzap/nz-turn-error-g</input>
      <kp>0.0</kp>
      <ki>nzap/gain/ki-turn</ki>
      <kd>0.0</kd>
      <trigger>nzap/turn-trim-windup</trigger>
      <clipto>
        <min>-nzap/gain/turn-trim-max-g</min>
        <max>nzap/gain/turn-trim-max-g</max>
      </clipto>
    </pid>
    <summer name="nzap/lift-horizontal-g">
      <input>nzap/nz-cmd-filtered-g</input>
      <input>nzap/turn-trim-g</input>
    </summer>
    <fcs_function name="nzap/bank-cmd-rad">
      <function>
        <atan2>
          <property>nzap/lift-horizontal-g</property>
          <property>nzap/lift-vertical-g</property>
        </atan2>
      </function>
    </fcs_function>
  </channel>

  <channel name="nzap-roll">
    <fcs_function name="nzap/roll-rate-cmd-rps">
      <function>
        <product>
          <property>nzap/gain/k-bank</property>
          <difference>
            <property>nzap/bank-cmd-rad</property>
            <property>attitude/phi-rad</property>
          </difference>
        </product>
      </function>
      <clipto>
        <min>-nzap/gain/roll-rate-max-rps</min>
        <max>nzap/gain/roll-rate-max-rps</max>
      </clipto>
    </fcs_function>
    <!-- Euler bank rate, not body roll rate: it is zero in a steady turn -->
    <summer name="nzap/roll-rate-error-rps">
      <input>nzap/roll-rate-cmd-rps</input>
      <input>-velocities/phidot-rad_sec</input>
    </summer>
    <switch name="nzap/aileron-windup">
      <default value="0"/>
      <test value="-1">nzap/engage lt 0.5</test>
      <test logic="OR" value="1">
        nzap/aileron-cmd ge 0.98
        nzap/aileron-cmd le -0.98
      </test>
    </switch>
    <pid name="nzap/aileron-pi">
      <input>nzap/roll-rate-error-rps</input>
      <kp>nzap/gain/kp-roll-rate</kp>
      <ki>nzap/gain/ki-roll-rate</ki>
      <kd>0.0</kd>
      <trigger>nzap/aileron-windup</trigger>
    </pid>
    <!-- feedforward of the rate command: a rate-command FBW (F-16) needs little from the PI -->
    <fcs_function name="nzap/aileron-cmd">
      <function>
        <sum>
          <property>nzap/aileron-pi</property>
          <product>
            <property>nzap/gain/k-roll-ff</property>
            <property>nzap/roll-rate-cmd-rps</property>
          </product>
        </sum>
      </function>
      <clipto>
        <min>-1</min>
        <max>1</max>
      </clipto>
    </fcs_function>
    <switch name="nzap/aileron-out">
      <default value="fcs/aileron-cmd-norm"/>
      <test value="nzap/aileron-cmd">nzap/engage ge 0.5</test>
      <output>fcs/aileron-cmd-norm</output>
    </switch>
  </channel>

  <channel name="nzap-yaw">
    <switch name="nzap/rudder-windup">
      <default value="0"/>
      <test value="-1">nzap/engage lt 0.5</test>
      <test logic="OR" value="1">
        nzap/rudder-pi ge 0.98
        nzap/rudder-pi le -0.98
      </test>
    </switch>
    <!-- positive rudder command raises sideslip: feed back -beta -->
    <pid name="nzap/rudder-pi">
      <input>-aero/beta-rad</input>
      <kp>nzap/gain/kp-beta</kp>
      <ki>nzap/gain/ki-beta</ki>
      <kd>0.0</kd>
      <trigger>nzap/rudder-windup</trigger>
      <clipto>
        <min>-1</min>
        <max>1</max>
      </clipto>
    </pid>
    <!-- yaw rate of a coordinated turn at the present bank, g sin(bank) cos(pitch) / V: fed
         forward so that an aircraft's own yaw damper (the F-16's has no washout) leaves the
         turn alone -->
    <fcs_function name="nzap/turn-yaw-rate-rps">
      <function>
        <quotient>
          <product>
            <value>32.174</value>
            <sin><property>attitude/phi-rad</property></sin>
            <cos><property>attitude/theta-rad</property></cos>
          </product>
          <max>
            <property>velocities/vt-fps</property>
            <value>1.0</value>
          </max>
        </quotient>
      </function>
    </fcs_function>
    <fcs_function name="nzap/rudder-cmd">
      <function>
        <sum>
          <property>nzap/rudder-pi</property>
          <product>
            <property>nzap/gain/k-turn-yaw-rate</property>
            <property>nzap/turn-yaw-rate-rps</property>
          </product>
        </sum>
      </function>
      <clipto>
        <min>-nzap/gain/rudder-cmd-max</min>
        <max>nzap/gain/rudder-cmd-max</max>
      </clipto>
    </fcs_function>
    <switch name="nzap/rudder-out">
      <default value="fcs/rudder-cmd-norm"/>
      <test value="nzap/rudder-cmd">nzap/engage ge 0.5</test>
      <output>fcs/rudder-cmd-norm</output>
    </switch>
  </channel>

  <channel name="nzap-pitch">
    <!-- lift of the commanded turn, sqrt(n_z^2 + (1 + dv)^2); while the bank is still short
         of the command only (1 + dv) / cos(bank), so the aircraft does not pull before it banks -->
    <fcs_function name="nzap/n-turn-g">
      <function>
        <min>
          <product>
            <property>nzap/lift-vertical-g</property>
            <property>nzap/inv-cos-bank</property>
          </product>
          <pow>
            <sum>
              <pow><property>nzap/lift-horizontal-g</property><value>2</value></pow>
              <pow><property>nzap/lift-vertical-g</property><value>2</value></pow>
            </sum>
            <value>0.5</value>
          </pow>
        </min>
      </function>
    </fcs_function>
    <!-- angle-of-attack protection cuts the command; g protection clips it -->
    <fcs_function name="nzap/n-cmd-g">
      <function>
        <difference>
          <property>nzap/n-turn-g</property>
          <product>
            <property>nzap/gain/k-alpha</property>
            <max>
              <value>0.0</value>
              <difference>
                <property>aero/alpha-deg</property>
                <property>nzap/gain/alpha-protect-deg</property>
              </difference>
            </max>
          </product>
        </difference>
      </function>
      <clipto>
        <min>nzap/gain/n-min-g</min>
        <max>nzap/gain/n-max-g</max>
      </clipto>
    </fcs_function>
    <summer name="nzap/n-error-g">
      <input>nzap/n-cmd-g</input>
      <input>-accelerations/Nz</input>
    </summer>
    <switch name="nzap/elevator-windup">
      <default value="0"/>
      <test value="-1">nzap/engage lt 0.5</test>
      <test logic="OR" value="1">
        nzap/elevator-cmd ge 0.98
        nzap/elevator-cmd le -0.98
      </test>
    </switch>
    <pid name="nzap/elevator-pi">
      <input>nzap/n-error-g</input>
      <kp>nzap/gain/kp-nz</kp>
      <ki>nzap/gain/ki-nz</ki>
      <kd>0.0</kd>
      <trigger>nzap/elevator-windup</trigger>
    </pid>
    <!-- JSBSim: positive elevator command is nose down -->
    <fcs_function name="nzap/elevator-cmd">
      <function>
        <difference>
          <product>
            <property>nzap/gain/k-pitch-rate</property>
            <property>velocities/q-aero-rad_sec</property>
          </product>
          <property>nzap/elevator-pi</property>
        </difference>
      </function>
      <clipto>
        <min>-1</min>
        <max>1</max>
      </clipto>
    </fcs_function>
    <switch name="nzap/elevator-out">
      <default value="fcs/elevator-cmd-norm"/>
      <test value="nzap/elevator-cmd">nzap/engage ge 0.5</test>
      <output>fcs/elevator-cmd-norm</output>
    </switch>
  </channel>

  <channel name="nzap-speed">
    <fcs_function name="nzap/tas-error-mps">
      <function>
        <difference>
          <property>nzap/tas-target-mps</property>
          <property>nzap/tas-mps</property>
        </difference>
      </function>
    </fcs_function>
    <switch name="nzap/throttle-windup">
      <default value="0"/>
      <test value="-1">nzap/engage lt 0.5</test>
      <test logic="OR" value="1">
        nzap/throttle-cmd ge 1.0
        nzap/throttle-cmd le 0.0
      </test>
    </switch>
    <pid name="nzap/throttle-pi">
      <input>nzap/tas-error-mps</input>
      <kp>nzap/gain/kp-tas</kp>
      <ki>nzap/gain/ki-tas</ki>
      <kd>0.0</kd>
      <trigger>nzap/throttle-windup</trigger>
    </pid>
    <summer name="nzap/throttle-cmd">
      <input>nzap/throttle-trim</input>
      <input>nzap/throttle-pi</input>
      <clipto>
        <min>0</min>
        <max>1</max>
      </clipto>
    </summer>
    <!-- THROTTLE_OUTPUTS -->
  </channel>
</system>
