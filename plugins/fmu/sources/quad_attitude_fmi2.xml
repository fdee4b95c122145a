<?xml version="1.0" encoding="UTF-8"?>
<!-- Template: build.py substitutes $$name placeholders (identifier, guid). -->
<fmiModelDescription fmiVersion="2.0" modelName="$model_name" guid="$guid"
    description="Quadrotor inner loop: PID on the 3-2-1 Euler angles, damped by the body rates, torque = inertia x angular-acceleration command, yaw error wrapped, limits"
    generationTool="vortexhub.plugins.fmu.build" variableNamingConvention="flat"
    numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="$model_identifier" canHandleVariableCommunicationStepSize="true"
      canGetAndSetFMUstate="true" canSerializeFMUstate="true"
      canNotUseMemoryManagementFunctions="true"/>
  <UnitDefinitions>
    <Unit name="1/s"><BaseUnit s="-1"/></Unit>
    <Unit name="1/s2"><BaseUnit s="-2"/></Unit>
    <Unit name="1/s3"><BaseUnit s="-3"/></Unit>
    <Unit name="N.m"><BaseUnit kg="1" m="2" s="-2"/></Unit>
    <Unit name="kg.m2"><BaseUnit kg="1" m="2"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/></Unit>
    <Unit name="rad/s"><BaseUnit s="-1" rad="1"/></Unit>
    <Unit name="rad/s2"><BaseUnit s="-2" rad="1"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="instantiation, termination requests"/>
    <Category name="logStatusWarning"/>
    <Category name="logStatusError"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.01"/>
  <ModelVariables>
    <!-- 1 --><ScalarVariable name="roll_sp" valueReference="1" causality="input" variability="continuous" description="roll set point"><Real unit="rad" start="0"/></ScalarVariable>
    <!-- 2 --><ScalarVariable name="pitch_sp" valueReference="2" causality="input" variability="continuous" description="pitch set point"><Real unit="rad" start="0"/></ScalarVariable>
    <!-- 3 --><ScalarVariable name="yaw_sp" valueReference="3" causality="input" variability="continuous" description="yaw set point"><Real unit="rad" start="0"/></ScalarVariable>
    <!-- 4 --><ScalarVariable name="roll" valueReference="4" causality="input" variability="continuous" description="roll (vehicle/euler[0])"><Real unit="rad" start="0"/></ScalarVariable>
    <!-- 5 --><ScalarVariable name="pitch" valueReference="5" causality="input" variability="continuous" description="pitch (vehicle/euler[1])"><Real unit="rad" start="0"/></ScalarVariable>
    <!-- 6 --><ScalarVariable name="yaw" valueReference="6" causality="input" variability="continuous" description="yaw (vehicle/euler[2])"><Real unit="rad" start="0"/></ScalarVariable>
    <!-- 7 --><ScalarVariable name="p" valueReference="7" causality="input" variability="continuous" description="roll rate (vehicle/omega_B[0])"><Real unit="rad/s" start="0"/></ScalarVariable>
    <!-- 8 --><ScalarVariable name="q" valueReference="8" causality="input" variability="continuous" description="pitch rate (vehicle/omega_B[1])"><Real unit="rad/s" start="0"/></ScalarVariable>
    <!-- 9 --><ScalarVariable name="r" valueReference="9" causality="input" variability="continuous" description="yaw rate (vehicle/omega_B[2])"><Real unit="rad/s" start="0"/></ScalarVariable>
    <!-- 10 --><ScalarVariable name="tau_x" valueReference="10" causality="output" variability="continuous" initial="calculated" description="roll torque command (body x), limited"><Real unit="N.m"/></ScalarVariable>
    <!-- 11 --><ScalarVariable name="tau_y" valueReference="11" causality="output" variability="continuous" initial="calculated" description="pitch torque command (body y), limited"><Real unit="N.m"/></ScalarVariable>
    <!-- 12 --><ScalarVariable name="tau_z" valueReference="12" causality="output" variability="continuous" initial="calculated" description="yaw torque command (body z), limited"><Real unit="N.m"/></ScalarVariable>
    <!-- 13 --><ScalarVariable name="Ixx" valueReference="13" causality="parameter" variability="tunable" initial="exact" description="roll inertia"><Real unit="kg.m2" start="0.0114"/></ScalarVariable>
    <!-- 14 --><ScalarVariable name="Iyy" valueReference="14" causality="parameter" variability="tunable" initial="exact" description="pitch inertia"><Real unit="kg.m2" start="0.0114"/></ScalarVariable>
    <!-- 15 --><ScalarVariable name="Izz" valueReference="15" causality="parameter" variability="tunable" initial="exact" description="yaw inertia"><Real unit="kg.m2" start="0.0208"/></ScalarVariable>
    <!-- 16 --><ScalarVariable name="kp_roll" valueReference="16" causality="parameter" variability="tunable" initial="exact" description="roll gain (natural frequency squared)"><Real unit="1/s2" start="100.0"/></ScalarVariable>
    <!-- 17 --><ScalarVariable name="ki_roll" valueReference="17" causality="parameter" variability="tunable" initial="exact" description="roll integral gain"><Real unit="1/s3" start="20.0"/></ScalarVariable>
    <!-- 18 --><ScalarVariable name="kd_roll" valueReference="18" causality="parameter" variability="tunable" initial="exact" description="roll damping on p (2 zeta omega_n)"><Real unit="1/s" start="14.0"/></ScalarVariable>
    <!-- 19 --><ScalarVariable name="kp_pitch" valueReference="19" causality="parameter" variability="tunable" initial="exact" description="pitch gain"><Real unit="1/s2" start="100.0"/></ScalarVariable>
    <!-- 20 --><ScalarVariable name="ki_pitch" valueReference="20" causality="parameter" variability="tunable" initial="exact" description="pitch integral gain"><Real unit="1/s3" start="20.0"/></ScalarVariable>
    <!-- 21 --><ScalarVariable name="kd_pitch" valueReference="21" causality="parameter" variability="tunable" initial="exact" description="pitch damping on q"><Real unit="1/s" start="14.0"/></ScalarVariable>
    <!-- 22 --><ScalarVariable name="kp_yaw" valueReference="22" causality="parameter" variability="tunable" initial="exact" description="yaw gain"><Real unit="1/s2" start="16.0"/></ScalarVariable>
    <!-- 23 --><ScalarVariable name="ki_yaw" valueReference="23" causality="parameter" variability="tunable" initial="exact" description="yaw integral gain"><Real unit="1/s3" start="2.0"/></ScalarVariable>
    <!-- 24 --><ScalarVariable name="kd_yaw" valueReference="24" causality="parameter" variability="tunable" initial="exact" description="yaw damping on r"><Real unit="1/s" start="8.0"/></ScalarVariable>
    <!-- 25 --><ScalarVariable name="tau_max_x" valueReference="25" causality="parameter" variability="tunable" initial="exact" description="roll torque limit (+-)"><Real unit="N.m" start="1.0"/></ScalarVariable>
    <!-- 26 --><ScalarVariable name="tau_max_y" valueReference="26" causality="parameter" variability="tunable" initial="exact" description="pitch torque limit (+-)"><Real unit="N.m" start="1.0"/></ScalarVariable>
    <!-- 27 --><ScalarVariable name="tau_max_z" valueReference="27" causality="parameter" variability="tunable" initial="exact" description="yaw torque limit (+-)"><Real unit="N.m" start="0.1"/></ScalarVariable>
    <!-- 28 --><ScalarVariable name="int_max" valueReference="28" causality="parameter" variability="tunable" initial="exact" description="limit of each integral term (angular acceleration)"><Real unit="rad/s2" start="5.0"/></ScalarVariable>
    <!-- 29 --><ScalarVariable name="n_steps" valueReference="100" causality="output" variability="discrete" initial="calculated" description="number of completed steps"><Integer/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="10" dependencies="1 4 7"/>
      <Unknown index="11" dependencies="2 5 8"/>
      <Unknown index="12" dependencies="3 6 9"/>
      <Unknown index="29" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="29" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
