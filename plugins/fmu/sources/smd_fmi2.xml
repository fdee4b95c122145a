<?xml version="1.0" encoding="UTF-8"?>
<!-- Template: build.py substitutes $$name placeholders (units, identifier, guid). -->
<fmiModelDescription fmiVersion="2.0" modelName="$model_name" guid="$guid"
    description="1-DOF spring-mass-damper m x'' + c x' + k x = F, exact step with F held"
    generationTool="vortexhub.plugins.fmu.build" variableNamingConvention="flat"
    numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="$model_identifier" canHandleVariableCommunicationStepSize="true"
      canGetAndSetFMUstate="true" canSerializeFMUstate="true"
      canNotUseMemoryManagementFunctions="true"/>
  <UnitDefinitions>
    <Unit name="$x_unit"/>
    <Unit name="$v_unit"/>
    <Unit name="$a_unit"/>
    <Unit name="$f_unit"/>
    <Unit name="$m_unit"/>
    <Unit name="$c_unit"/>
    <Unit name="$k_unit"/>
    <Unit name="s"/>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="instantiation, termination requests"/>
    <Category name="logStatusWarning"/>
    <Category name="logStatusError"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.01"/>
  <ModelVariables>
    <!-- 1 --><ScalarVariable name="x" valueReference="1" causality="output" variability="continuous" initial="calculated" description="displacement"><Real unit="$x_unit"/></ScalarVariable>
    <!-- 2 --><ScalarVariable name="v" valueReference="2" causality="output" variability="continuous" initial="calculated" description="velocity"><Real unit="$v_unit"/></ScalarVariable>
    <!-- 3 --><ScalarVariable name="a" valueReference="3" causality="output" variability="continuous" initial="calculated" description="acceleration (depends on F)"><Real unit="$a_unit"/></ScalarVariable>
    <!-- 4 --><ScalarVariable name="F" valueReference="4" causality="input" variability="continuous" description="applied load"><Real unit="$f_unit" start="0"/></ScalarVariable>
    <!-- 5 --><ScalarVariable name="m" valueReference="5" causality="parameter" variability="fixed" initial="exact" description="mass (or inertia)"><Real unit="$m_unit" start="1" min="1e-300"/></ScalarVariable>
    <!-- 6 --><ScalarVariable name="c" valueReference="6" causality="parameter" variability="fixed" initial="exact" description="damping"><Real unit="$c_unit" start="0.4"/></ScalarVariable>
    <!-- 7 --><ScalarVariable name="k" valueReference="7" causality="parameter" variability="fixed" initial="exact" description="stiffness"><Real unit="$k_unit" start="4"/></ScalarVariable>
    <!-- 8 --><ScalarVariable name="x0" valueReference="8" causality="parameter" variability="fixed" initial="exact" description="initial displacement"><Real unit="$x_unit" start="0"/></ScalarVariable>
    <!-- 9 --><ScalarVariable name="v0" valueReference="9" causality="parameter" variability="fixed" initial="exact" description="initial velocity"><Real unit="$v_unit" start="0"/></ScalarVariable>
    <!-- 10 --><ScalarVariable name="fail_at_time" valueReference="10" causality="parameter" variability="tunable" initial="exact" description="doStep fails with fmi2Error past this time (negative: never)"><Real unit="s" start="-1"/></ScalarVariable>
    <!-- 11 --><ScalarVariable name="terminate_at_time" valueReference="11" causality="parameter" variability="tunable" initial="exact" description="doStep asks to terminate at this time (negative: never)"><Real unit="s" start="-1"/></ScalarVariable>
    <!-- 12 --><ScalarVariable name="n_steps" valueReference="100" causality="output" variability="discrete" initial="calculated" description="number of completed steps"><Integer/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="1" dependencies=""/>
      <Unknown index="2" dependencies=""/>
      <Unknown index="3" dependencies="4"/>
      <Unknown index="12" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="1" dependencies="8"/>
      <Unknown index="2" dependencies="9"/>
      <Unknown index="3" dependencies="4 5 6 7 8 9"/>
      <Unknown index="12" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
