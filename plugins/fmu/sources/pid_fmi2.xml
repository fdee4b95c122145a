<?xml version="1.0" encoding="UTF-8"?>
<!-- Template: build.py substitutes $$name placeholders (identifier, guid). -->
<fmiModelDescription fmiVersion="2.0" modelName="$model_name" guid="$guid"
    description="Discrete PID sampled at the communication points (output held one step)"
    generationTool="vortexhub.plugins.fmu.build" variableNamingConvention="flat"
    numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="$model_identifier" canHandleVariableCommunicationStepSize="true"
      canGetAndSetFMUstate="true" canSerializeFMUstate="true"
      canNotUseMemoryManagementFunctions="true"/>
  <UnitDefinitions>
    <Unit name="s"/>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="instantiation, termination requests"/>
    <Category name="logStatusWarning"/>
    <Category name="logStatusError"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.01"/>
  <ModelVariables>
    <!-- 1 --><ScalarVariable name="setpoint" valueReference="1" causality="input" variability="continuous" description="set point r"><Real start="0"/></ScalarVariable>
    <!-- 2 --><ScalarVariable name="measurement" valueReference="2" causality="input" variability="continuous" description="measured value y"><Real start="0"/></ScalarVariable>
    <!-- 3 --><ScalarVariable name="u" valueReference="3" causality="output" variability="discrete" initial="calculated" description="command, held over the next step"><Real/></ScalarVariable>
    <!-- 4 --><ScalarVariable name="kp" valueReference="4" causality="parameter" variability="tunable" initial="exact" description="proportional gain"><Real start="1"/></ScalarVariable>
    <!-- 5 --><ScalarVariable name="ki" valueReference="5" causality="parameter" variability="tunable" initial="exact" description="integral gain [1/s]"><Real start="0"/></ScalarVariable>
    <!-- 6 --><ScalarVariable name="kd" valueReference="6" causality="parameter" variability="tunable" initial="exact" description="derivative gain [s]"><Real start="0"/></ScalarVariable>
    <!-- 7 --><ScalarVariable name="u_min" valueReference="7" causality="parameter" variability="tunable" initial="exact" description="lower output limit"><Real start="-1e30"/></ScalarVariable>
    <!-- 8 --><ScalarVariable name="u_max" valueReference="8" causality="parameter" variability="tunable" initial="exact" description="upper output limit"><Real start="1e30"/></ScalarVariable>
    <!-- 9 --><ScalarVariable name="u_start" valueReference="9" causality="parameter" variability="fixed" initial="exact" description="output before the first step and while disabled"><Real start="0"/></ScalarVariable>
    <!-- 10 --><ScalarVariable name="fail_at_time" valueReference="10" causality="parameter" variability="tunable" initial="exact" description="doStep fails with fmi2Error past this time (negative: never)"><Real unit="s" start="-1"/></ScalarVariable>
    <!-- 11 --><ScalarVariable name="terminate_at_time" valueReference="11" causality="parameter" variability="tunable" initial="exact" description="doStep asks to terminate at this time (negative: never)"><Real unit="s" start="-1"/></ScalarVariable>
    <!-- 12 --><ScalarVariable name="n_steps" valueReference="100" causality="output" variability="discrete" initial="calculated" description="number of completed steps"><Integer/></ScalarVariable>
    <!-- 13 --><ScalarVariable name="enable" valueReference="200" causality="input" variability="discrete" description="false: output u_start, integrator held"><Boolean start="true"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="3" dependencies=""/>
      <Unknown index="12" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="3" dependencies="9"/>
      <Unknown index="12" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
