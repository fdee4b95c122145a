<?xml version="1.0" encoding="UTF-8"?>
<!-- Template: build.py substitutes $$name placeholders (identifier, guid). -->
<fmiModelDescription fmiVersion="2.0" modelName="$model_name" guid="$guid"
    description="Quadrotor outer loop (NED): altitude PID with hover feed-forward m g and tilt compensation, horizontal position P -> velocity PID cascade -> roll/pitch set points"
    generationTool="vortexhub.plugins.fmu.build" variableNamingConvention="flat"
    numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="$model_identifier" canHandleVariableCommunicationStepSize="true"
      canGetAndSetFMUstate="true" canSerializeFMUstate="true"
      canNotUseMemoryManagementFunctions="true"/>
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
    <!-- 1 --><ScalarVariable name="x_sp" valueReference="1" causality="input" variability="continuous" description="position set point, north (NED)"><Real unit="m" start="0"/></ScalarVariable>
    <!-- 2 --><ScalarVariable name="y_sp" valueReference="2" causality="input" variability="continuous" description="position set point, east"><Real unit="m" start="0"/></ScalarVariable>
    <!-- 3 --><ScalarVariable name="z_sp" valueReference="3" causality="input" variability="continuous" description="position set point, down (negative above the start point)"><Real unit="m" start="0"/></ScalarVariable>
    <!-- 4 --><ScalarVariable name="x" valueReference="4" causality="input" variability="continuous" description="position, north (vehicle/position_N[0])"><Real unit="m" start="0"/></ScalarVariable>
    <!-- 5 --><ScalarVariable name="y" valueReference="5" causality="input" variability="continuous" description="position, east (vehicle/position_N[1])"><Real unit="m" start="0"/></ScalarVariable>
    <!-- 6 --><ScalarVariable name="z" valueReference="6" causality="input" variability="continuous" description="position, down (vehicle/position_N[2])"><Real unit="m" start="0"/></ScalarVariable>
    <!-- 7 --><ScalarVariable name="vx" valueReference="7" causality="input" variability="continuous" description="velocity, north (vehicle/v_N[0])"><Real unit="m/s" start="0"/></ScalarVariable>
    <!-- 8 --><ScalarVariable name="vy" valueReference="8" causality="input" variability="continuous" description="velocity, east (vehicle/v_N[1])"><Real unit="m/s" start="0"/></ScalarVariable>
    <!-- 9 --><ScalarVariable name="vz" valueReference="9" causality="input" variability="continuous" description="velocity, down (vehicle/v_N[2])"><Real unit="m/s" start="0"/></ScalarVariable>
    <!-- 10 --><ScalarVariable name="yaw_sp" valueReference="10" causality="input" variability="continuous" description="heading set point (3-2-1 yaw)"><Real unit="rad" start="0"/></ScalarVariable>
    <!-- 11 --><ScalarVariable name="thrust" valueReference="11" causality="output" variability="continuous" initial="calculated" description="collective thrust command along -z_B, limited"><Real unit="N"/></ScalarVariable>
    <!-- 12 --><ScalarVariable name="roll_cmd" valueReference="12" causality="output" variability="continuous" initial="calculated" description="roll set point for the attitude loop"><Real unit="rad"/></ScalarVariable>
    <!-- 13 --><ScalarVariable name="pitch_cmd" valueReference="13" causality="output" variability="continuous" initial="calculated" description="pitch set point for the attitude loop"><Real unit="rad"/></ScalarVariable>
    <!-- 14 --><ScalarVariable name="yaw_cmd" valueReference="14" causality="output" variability="continuous" initial="calculated" description="yaw set point for the attitude loop (= yaw_sp)"><Real unit="rad"/></ScalarVariable>
    <!-- 15 --><ScalarVariable name="vx_sp" valueReference="15" causality="output" variability="continuous" initial="calculated" description="velocity set point, north (after the limit v_xy_max)"><Real unit="m/s"/></ScalarVariable>
    <!-- 16 --><ScalarVariable name="vy_sp" valueReference="16" causality="output" variability="continuous" initial="calculated" description="velocity set point, east (after the limit v_xy_max)"><Real unit="m/s"/></ScalarVariable>
    <!-- 17 --><ScalarVariable name="mass" valueReference="17" causality="parameter" variability="tunable" initial="exact" description="vehicle mass (hover feed-forward m g)"><Real unit="kg" start="1.2"/></ScalarVariable>
    <!-- 18 --><ScalarVariable name="g" valueReference="18" causality="parameter" variability="tunable" initial="exact" description="gravitational acceleration"><Real unit="m/s2" start="9.80665"/></ScalarVariable>
    <!-- 19 --><ScalarVariable name="kp_z" valueReference="19" causality="parameter" variability="tunable" initial="exact" description="altitude gain: down acceleration per metre of error"><Real unit="1/s2" start="4.0"/></ScalarVariable>
    <!-- 20 --><ScalarVariable name="ki_z" valueReference="20" causality="parameter" variability="tunable" initial="exact" description="altitude integral gain"><Real unit="1/s3" start="2.0"/></ScalarVariable>
    <!-- 21 --><ScalarVariable name="kd_z" valueReference="21" causality="parameter" variability="tunable" initial="exact" description="altitude damping on the down velocity"><Real unit="1/s" start="2.8"/></ScalarVariable>
    <!-- 22 --><ScalarVariable name="kp_xy" valueReference="22" causality="parameter" variability="tunable" initial="exact" description="horizontal position gain: velocity set point per metre"><Real unit="1/s" start="1.0"/></ScalarVariable>
    <!-- 23 --><ScalarVariable name="v_xy_max" valueReference="23" causality="parameter" variability="tunable" initial="exact" description="limit of the horizontal velocity set point"><Real unit="m/s" start="3.0"/></ScalarVariable>
    <!-- 24 --><ScalarVariable name="kp_vxy" valueReference="24" causality="parameter" variability="tunable" initial="exact" description="horizontal velocity gain: acceleration per m/s"><Real unit="1/s" start="3.0"/></ScalarVariable>
    <!-- 25 --><ScalarVariable name="ki_vxy" valueReference="25" causality="parameter" variability="tunable" initial="exact" description="horizontal velocity integral gain"><Real unit="1/s2" start="0.0"/></ScalarVariable>
    <!-- 26 --><ScalarVariable name="kd_vxy" valueReference="26" causality="parameter" variability="tunable" initial="exact" description="horizontal velocity derivative gain (on the measured velocity, backward difference over the last step)"><Real start="0.0"/></ScalarVariable>
    <!-- 27 --><ScalarVariable name="tilt_max" valueReference="27" causality="parameter" variability="tunable" initial="exact" description="limit of the thrust tilt from the vertical (the horizontal acceleration is scaled down to meet it)"><Real unit="rad" start="0.5235987755982988"/></ScalarVariable>
    <!-- 28 --><ScalarVariable name="thrust_min" valueReference="28" causality="parameter" variability="tunable" initial="exact" description="lower thrust limit"><Real unit="N" start="1.0"/></ScalarVariable>
    <!-- 29 --><ScalarVariable name="thrust_max" valueReference="29" causality="parameter" variability="tunable" initial="exact" description="upper thrust limit"><Real unit="N" start="25.0"/></ScalarVariable>
    <!-- 30 --><ScalarVariable name="a_int_max" valueReference="30" causality="parameter" variability="tunable" initial="exact" description="limit of each integral term (acceleration)"><Real unit="m/s2" start="3.0"/></ScalarVariable>
    <!-- 31 --><ScalarVariable name="vx_ff" valueReference="31" causality="input" variability="continuous" description="velocity feed-forward, north (added to the velocity set point)"><Real unit="m/s" start="0"/></ScalarVariable>
    <!-- 32 --><ScalarVariable name="vy_ff" valueReference="32" causality="input" variability="continuous" description="velocity feed-forward, east"><Real unit="m/s" start="0"/></ScalarVariable>
    <!-- 33 --><ScalarVariable name="vz_ff" valueReference="33" causality="input" variability="continuous" description="velocity feed-forward, down (the altitude damping acts on vz_ff - vz)"><Real unit="m/s" start="0"/></ScalarVariable>
    <!-- 34 --><ScalarVariable name="z_int_zone" valueReference="34" causality="parameter" variability="tunable" initial="exact" description="the altitude integral runs only while |z_sp - z| is within this band (integral separation)"><Real unit="m" start="0.3"/></ScalarVariable>
    <!-- 35 --><ScalarVariable name="xy_int_zone" valueReference="35" causality="parameter" variability="tunable" initial="exact" description="the velocity integrals run only while the horizontal position error is within this band"><Real unit="m" start="0.3"/></ScalarVariable>
    <!-- 36 --><ScalarVariable name="n_steps" valueReference="100" causality="output" variability="discrete" initial="calculated" description="number of completed steps"><Integer/></ScalarVariable>
    <!-- 37 --><ScalarVariable name="ax_ff" valueReference="42" causality="input" variability="continuous" description="acceleration feed-forward, north (the set point's own acceleration, added to the velocity loop's)"><Real unit="m/s2" start="0"/></ScalarVariable>
    <!-- 38 --><ScalarVariable name="ay_ff" valueReference="43" causality="input" variability="continuous" description="acceleration feed-forward, east"><Real unit="m/s2" start="0"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="11" dependencies="1 2 3 4 5 6 7 8 9 10 31 32 33 37 38"/>
      <Unknown index="12" dependencies="1 2 3 4 5 6 7 8 9 10 31 32 33 37 38"/>
      <Unknown index="13" dependencies="1 2 3 4 5 6 7 8 9 10 31 32 33 37 38"/>
      <Unknown index="14" dependencies="10"/>
      <Unknown index="15" dependencies="1 2 4 5 31 32"/>
      <Unknown index="16" dependencies="1 2 4 5 31 32"/>
      <Unknown index="36" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="36" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
