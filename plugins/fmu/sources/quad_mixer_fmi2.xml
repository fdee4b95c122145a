<?xml version="1.0" encoding="UTF-8"?>
<!-- Template: build.py substitutes $$name placeholders (identifier, guid). -->
<fmiModelDescription fmiVersion="2.0" modelName="$model_name" guid="$guid"
    description="Quadrotor X mixer (PX4 quad X numbering): thrust and body torques to four rpm commands through the inverse allocation matrix, thrusts >= 0, rpm limits"
    generationTool="vortexhub.plugins.fmu.build" variableNamingConvention="flat"
    numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="$model_identifier" canHandleVariableCommunicationStepSize="true"
      canGetAndSetFMUstate="true" canSerializeFMUstate="true"
      canNotUseMemoryManagementFunctions="true"/>
  <UnitDefinitions>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="N.m"><BaseUnit kg="1" m="2" s="-2"/></Unit>
    <Unit name="N.m/rpm2"><BaseUnit kg="1" m="2" rad="-2" factor="91.18906527810401"/></Unit>
    <Unit name="N/rpm2"><BaseUnit kg="1" m="1" rad="-2" factor="91.18906527810401"/></Unit>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/></Unit>
    <Unit name="rpm"><BaseUnit s="-1" rad="1" factor="0.10471975511965977"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="instantiation, termination requests"/>
    <Category name="logStatusWarning"/>
    <Category name="logStatusError"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.01"/>
  <ModelVariables>
    <!-- 1 --><ScalarVariable name="thrust" valueReference="1" causality="input" variability="continuous" description="collective thrust command along -z_B"><Real unit="N" start="0"/></ScalarVariable>
    <!-- 2 --><ScalarVariable name="tau_x" valueReference="2" causality="input" variability="continuous" description="roll torque command (body x)"><Real unit="N.m" start="0"/></ScalarVariable>
    <!-- 3 --><ScalarVariable name="tau_y" valueReference="3" causality="input" variability="continuous" description="pitch torque command (body y)"><Real unit="N.m" start="0"/></ScalarVariable>
    <!-- 4 --><ScalarVariable name="tau_z" valueReference="4" causality="input" variability="continuous" description="yaw torque command (body z)"><Real unit="N.m" start="0"/></ScalarVariable>
    <!-- 5 --><ScalarVariable name="rpm_1" valueReference="5" causality="output" variability="continuous" initial="calculated" description="rpm command of rotor 1"><Real unit="rpm"/></ScalarVariable>
    <!-- 6 --><ScalarVariable name="rpm_2" valueReference="6" causality="output" variability="continuous" initial="calculated" description="rpm command of rotor 2"><Real unit="rpm"/></ScalarVariable>
    <!-- 7 --><ScalarVariable name="rpm_3" valueReference="7" causality="output" variability="continuous" initial="calculated" description="rpm command of rotor 3"><Real unit="rpm"/></ScalarVariable>
    <!-- 8 --><ScalarVariable name="rpm_4" valueReference="8" causality="output" variability="continuous" initial="calculated" description="rpm command of rotor 4"><Real unit="rpm"/></ScalarVariable>
    <!-- 9 --><ScalarVariable name="thrust_1" valueReference="9" causality="output" variability="continuous" initial="calculated" description="thrust of rotor 1 at its rpm command, k_T rpm^2"><Real unit="N"/></ScalarVariable>
    <!-- 10 --><ScalarVariable name="thrust_2" valueReference="10" causality="output" variability="continuous" initial="calculated" description="thrust of rotor 2 at its rpm command, k_T rpm^2"><Real unit="N"/></ScalarVariable>
    <!-- 11 --><ScalarVariable name="thrust_3" valueReference="11" causality="output" variability="continuous" initial="calculated" description="thrust of rotor 3 at its rpm command, k_T rpm^2"><Real unit="N"/></ScalarVariable>
    <!-- 12 --><ScalarVariable name="thrust_4" valueReference="12" causality="output" variability="continuous" initial="calculated" description="thrust of rotor 4 at its rpm command, k_T rpm^2"><Real unit="N"/></ScalarVariable>
    <!-- 13 --><ScalarVariable name="arm_length" valueReference="13" causality="parameter" variability="tunable" initial="exact" description="distance of every rotor hub from the centre"><Real unit="m" start="0.225"/></ScalarVariable>
    <!-- 14 --><ScalarVariable name="arm_angle" valueReference="14" causality="parameter" variability="tunable" initial="exact" description="angle of the front-right arm from the body x axis (pi/4: square X)"><Real unit="rad" start="0.7853981633974483"/></ScalarVariable>
    <!-- 15 --><ScalarVariable name="k_T" valueReference="15" causality="parameter" variability="tunable" initial="exact" description="thrust coefficient: T = k_T rpm^2"><Real unit="N/rpm2" start="8.13e-08"/></ScalarVariable>
    <!-- 16 --><ScalarVariable name="k_Q" valueReference="16" causality="parameter" variability="tunable" initial="exact" description="torque coefficient: Q = k_Q rpm^2"><Real unit="N.m/rpm2" start="1.1e-09"/></ScalarVariable>
    <!-- 17 --><ScalarVariable name="rpm_min" valueReference="17" causality="parameter" variability="tunable" initial="exact" description="lower rpm limit"><Real unit="rpm" start="0.0"/></ScalarVariable>
    <!-- 18 --><ScalarVariable name="rpm_max" valueReference="18" causality="parameter" variability="tunable" initial="exact" description="upper rpm limit"><Real unit="rpm" start="9000.0"/></ScalarVariable>
    <!-- 19 --><ScalarVariable name="n_saturated" valueReference="100" causality="output" variability="discrete" initial="calculated" description="rotors whose rpm was clipped (T_i below 0 or an rpm limit)"><Integer/></ScalarVariable>
    <!-- 20 --><ScalarVariable name="dir_1" valueReference="101" causality="parameter" variability="fixed" initial="exact" description="rotation sense of rotor 1: +1 CCW seen from above (angular velocity along -z_B), -1 CW"><Integer start="1"/></ScalarVariable>
    <!-- 21 --><ScalarVariable name="dir_2" valueReference="102" causality="parameter" variability="fixed" initial="exact" description="rotation sense of rotor 2: +1 CCW seen from above (angular velocity along -z_B), -1 CW"><Integer start="1"/></ScalarVariable>
    <!-- 22 --><ScalarVariable name="dir_3" valueReference="103" causality="parameter" variability="fixed" initial="exact" description="rotation sense of rotor 3: +1 CCW seen from above (angular velocity along -z_B), -1 CW"><Integer start="-1"/></ScalarVariable>
    <!-- 23 --><ScalarVariable name="dir_4" valueReference="104" causality="parameter" variability="fixed" initial="exact" description="rotation sense of rotor 4: +1 CCW seen from above (angular velocity along -z_B), -1 CW"><Integer start="-1"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="5" dependencies="1 2 3 4"/>
      <Unknown index="6" dependencies="1 2 3 4"/>
      <Unknown index="7" dependencies="1 2 3 4"/>
      <Unknown index="8" dependencies="1 2 3 4"/>
      <Unknown index="9" dependencies="1 2 3 4"/>
      <Unknown index="10" dependencies="1 2 3 4"/>
      <Unknown index="11" dependencies="1 2 3 4"/>
      <Unknown index="12" dependencies="1 2 3 4"/>
      <Unknown index="19" dependencies="1 2 3 4"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="19"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
