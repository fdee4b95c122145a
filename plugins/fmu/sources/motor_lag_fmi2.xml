<?xml version="1.0" encoding="UTF-8"?>
<!-- Template: build.py substitutes $$name placeholders (identifier, guid). -->
<fmiModelDescription fmiVersion="2.0" modelName="$model_name" guid="$guid"
    description="First-order lag on four rotor speeds, exact over the step with the command held: rpm(t+h) = cmd + (rpm(t) - cmd) exp(-h/tau)"
    generationTool="vortexhub.plugins.fmu.build" variableNamingConvention="flat"
    numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="$model_identifier" canHandleVariableCommunicationStepSize="true"
      canGetAndSetFMUstate="true" canSerializeFMUstate="true"
      canNotUseMemoryManagementFunctions="true"/>
  <UnitDefinitions>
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
    <!-- 1 --><ScalarVariable name="rpm_cmd_1" valueReference="1" causality="input" variability="continuous" description="rpm command of rotor 1"><Real unit="rpm" start="0"/></ScalarVariable>
    <!-- 2 --><ScalarVariable name="rpm_cmd_2" valueReference="2" causality="input" variability="continuous" description="rpm command of rotor 2"><Real unit="rpm" start="0"/></ScalarVariable>
    <!-- 3 --><ScalarVariable name="rpm_cmd_3" valueReference="3" causality="input" variability="continuous" description="rpm command of rotor 3"><Real unit="rpm" start="0"/></ScalarVariable>
    <!-- 4 --><ScalarVariable name="rpm_cmd_4" valueReference="4" causality="input" variability="continuous" description="rpm command of rotor 4"><Real unit="rpm" start="0"/></ScalarVariable>
    <!-- 5 --><ScalarVariable name="rpm_1" valueReference="5" causality="output" variability="continuous" initial="calculated" description="rpm of rotor 1"><Real unit="rpm"/></ScalarVariable>
    <!-- 6 --><ScalarVariable name="rpm_2" valueReference="6" causality="output" variability="continuous" initial="calculated" description="rpm of rotor 2"><Real unit="rpm"/></ScalarVariable>
    <!-- 7 --><ScalarVariable name="rpm_3" valueReference="7" causality="output" variability="continuous" initial="calculated" description="rpm of rotor 3"><Real unit="rpm"/></ScalarVariable>
    <!-- 8 --><ScalarVariable name="rpm_4" valueReference="8" causality="output" variability="continuous" initial="calculated" description="rpm of rotor 4"><Real unit="rpm"/></ScalarVariable>
    <!-- 9 --><ScalarVariable name="tau" valueReference="9" causality="parameter" variability="fixed" initial="exact" description="time constant (0: the command is reached in one step)"><Real unit="s" start="0.05"/></ScalarVariable>
    <!-- 10 --><ScalarVariable name="rpm_start" valueReference="10" causality="parameter" variability="fixed" initial="exact" description="rpm of every rotor at the start"><Real unit="rpm" start="0.0"/></ScalarVariable>
    <!-- 11 --><ScalarVariable name="n_steps" valueReference="100" causality="output" variability="discrete" initial="calculated" description="number of completed steps"><Integer/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="11" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="11" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
