<?xml version="1.0" encoding="UTF-8"?>
<!-- Template: build.py substitutes $$name placeholders (identifier, token). -->
<fmiModelDescription fmiVersion="3.0" modelName="$model_name" instantiationToken="$guid"
    description="Quadrotor outer loop (NED): altitude PID with hover feed-forward m g and tilt compensation, horizontal position P -> velocity PID cascade -> roll/pitch set points"
    generationTool="vortexhub.plugins.fmu.build" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="$model_identifier" canHandleVariableCommunicationStepSize="true"
      canGetAndSetFMUState="true" canSerializeFMUState="true" hasEventMode="false"
      providesIntermediateUpdate="false" canReturnEarlyAfterIntermediateUpdate="false"/>
  <UnitDefinitions>
    <Unit name="1/s"><BaseUnit s="-1"/></Unit>
    <Unit name="1/s2"><BaseUnit s="-2"/></Unit>
    <Unit name="1/s3"><BaseUnit s="-3"/></Unit>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="kg"><BaseUnit kg="1"/></Unit>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="instantiation, termination requests"/>
    <Category name="logStatusWarning"/>
    <Category name="logStatusError"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.01"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="x_sp" valueReference="1" causality="input" variability="continuous" start="0" unit="m" description="position set point, north (NED)"/>
    <Float64 name="y_sp" valueReference="2" causality="input" variability="continuous" start="0" unit="m" description="position set point, east"/>
    <Float64 name="z_sp" valueReference="3" causality="input" variability="continuous" start="0" unit="m" description="position set point, down (negative above the start point)"/>
    <Float64 name="x" valueReference="4" causality="input" variability="continuous" start="0" unit="m" description="position, north (vehicle/position_N[0])"/>
    <Float64 name="y" valueReference="5" causality="input" variability="continuous" start="0" unit="m" description="position, east (vehicle/position_N[1])"/>
    <Float64 name="z" valueReference="6" causality="input" variability="continuous" start="0" unit="m" description="position, down (vehicle/position_N[2])"/>
    <Float64 name="vx" valueReference="7" causality="input" variability="continuous" start="0" unit="m/s" description="velocity, north (vehicle/v_N[0])"/>
    <Float64 name="vy" valueReference="8" causality="input" variability="continuous" start="0" unit="m/s" description="velocity, east (vehicle/v_N[1])"/>
    <Float64 name="vz" valueReference="9" causality="input" variability="continuous" start="0" unit="m/s" description="velocity, down (vehicle/v_N[2])"/>
    <Float64 name="yaw_sp" valueReference="10" causality="input" variability="continuous" start="0" unit="rad" description="heading set point (3-2-1 yaw)"/>
    <Float64 name="thrust" valueReference="11" causality="output" variability="continuous" initial="calculated" unit="N" description="collective thrust command along -z_B, limited"/>
    <Float64 name="roll_cmd" valueReference="12" causality="output" variability="continuous" initial="calculated" unit="rad" description="roll set point for the attitude loop"/>
    <Float64 name="pitch_cmd" valueReference="13" causality="output" variability="continuous" initial="calculated" unit="rad" description="pitch set point for the attitude loop"/>
    <Float64 name="yaw_cmd" valueReference="14" causality="output" variability="continuous" initial="calculated" unit="rad" description="yaw set point for the attitude loop (= yaw_sp)"/>
    <Float64 name="vx_sp" valueReference="15" causality="output" variability="continuous" initial="calculated" unit="m/s" description="velocity set point, north (after the limit v_xy_max)"/>
    <Float64 name="vy_sp" valueReference="16" causality="output" variability="continuous" initial="calculated" unit="m/s" description="velocity set point, east (after the limit v_xy_max)"/>
    <Float64 name="mass" valueReference="17" causality="parameter" variability="tunable" start="1.2" unit="kg" description="vehicle mass (hover feed-forward m g)"/>
    <Float64 name="g" valueReference="18" causality="parameter" variability="tunable" start="9.80665" unit="m/s2" description="gravitational acceleration"/>
    <Float64 name="kp_z" valueReference="19" causality="parameter" variability="tunable" start="4.0" unit="1/s2" description="altitude gain: down acceleration per metre of error"/>
    <Float64 name="ki_z" valueReference="20" causality="parameter" variability="tunable" start="2.0" unit="1/s3" description="altitude integral gain"/>
    <Float64 name="kd_z" valueReference="21" causality="parameter" variability="tunable" start="2.8" unit="1/s" description="altitude damping on the down velocity"/>
    <Float64 name="kp_xy" valueReference="22" causality="parameter" variability="tunable" start="1.0" unit="1/s" description="horizontal position gain: velocity set point per metre"/>
    <Float64 name="v_xy_max" valueReference="23" causality="parameter" variability="tunable" start="3.0" unit="m/s" description="limit of the horizontal velocity set point"/>
    <Float64 name="kp_vxy" valueReference="24" causality="parameter" variability="tunable" start="3.0" unit="1/s" description="horizontal velocity gain: acceleration per m/s"/>
    <Float64 name="ki_vxy" valueReference="25" causality="parameter" variability="tunable" start="0.0" unit="1/s2" description="horizontal velocity integral gain"/>
    <Float64 name="kd_vxy" valueReference="26" causality="parameter" variability="tunable" start="0.0" description="horizontal velocity derivative gain (on the measured velocity, backward difference over the last step)"/>
    <Float64 name="tilt_max" valueReference="27" causality="parameter" variability="tunable" start="0.5235987755982988" unit="rad" description="limit of the thrust tilt from the vertical (the horizontal acceleration is scaled down to meet it)"/>
    <Float64 name="thrust_min" valueReference="28" causality="parameter" variability="tunable" start="1.0" unit="N" description="lower thrust limit"/>
    <Float64 name="thrust_max" valueReference="29" causality="parameter" variability="tunable" start="25.0" unit="N" description="upper thrust limit"/>
    <Float64 name="a_int_max" valueReference="30" causality="parameter" variability="tunable" start="3.0" unit="m/s2" description="limit of each integral term (acceleration)"/>
    <Float64 name="vx_ff" valueReference="31" causality="input" variability="continuous" start="0" unit="m/s" description="velocity feed-forward, north (added to the velocity set point)"/>
    <Float64 name="vy_ff" valueReference="32" causality="input" variability="continuous" start="0" unit="m/s" description="velocity feed-forward, east"/>
    <Float64 name="vz_ff" valueReference="33" causality="input" variability="continuous" start="0" unit="m/s" description="velocity feed-forward, down (the altitude damping acts on vz_ff - vz)"/>
    <Float64 name="z_int_zone" valueReference="34" causality="parameter" variability="tunable" start="0.3" unit="m" description="the altitude integral runs only while |z_sp - z| is within this band (integral separation)"/>
    <Float64 name="xy_int_zone" valueReference="35" causality="parameter" variability="tunable" start="0.3" unit="m" description="the velocity integrals run only while the horizontal position error is within this band"/>
    <Int32 name="n_steps" valueReference="100" causality="output" variability="discrete" initial="calculated" description="number of completed steps"/>
    <Float64 name="ax_ff" valueReference="42" causality="input" variability="continuous" start="0" unit="m/s2" description="acceleration feed-forward, north (the set point's own acceleration, added to the velocity loop's)"/>
    <Float64 name="ay_ff" valueReference="43" causality="input" variability="continuous" start="0" unit="m/s2" description="acceleration feed-forward, east"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="11" dependencies="1 2 3 4 5 6 7 8 9 10 31 32 33 42 43"/>
    <Output valueReference="12" dependencies="1 2 3 4 5 6 7 8 9 10 31 32 33 42 43"/>
    <Output valueReference="13" dependencies="1 2 3 4 5 6 7 8 9 10 31 32 33 42 43"/>
    <Output valueReference="14" dependencies="10"/>
    <Output valueReference="15" dependencies="1 2 4 5 31 32"/>
    <Output valueReference="16" dependencies="1 2 4 5 31 32"/>
    <Output valueReference="100" dependencies=""/>
    <InitialUnknown valueReference="11"/>
    <InitialUnknown valueReference="12"/>
    <InitialUnknown valueReference="13"/>
    <InitialUnknown valueReference="14"/>
    <InitialUnknown valueReference="15"/>
    <InitialUnknown valueReference="16"/>
    <InitialUnknown valueReference="100" dependencies=""/>
  </ModelStructure>
</fmiModelDescription>
