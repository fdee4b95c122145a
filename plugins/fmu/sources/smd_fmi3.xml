<?xml version="1.0" encoding="UTF-8"?>
<!-- Template: build.py substitutes $$name placeholders (units, identifier, token). -->
<fmiModelDescription fmiVersion="3.0" modelName="$model_name" instantiationToken="$guid"
    description="1-DOF spring-mass-damper m x'' + c x' + k x = F, exact step with F held"
    generationTool="vortexhub.plugins.fmu.build" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="$model_identifier" canHandleVariableCommunicationStepSize="true"
      canGetAndSetFMUState="true" canSerializeFMUState="true" hasEventMode="false"
      providesIntermediateUpdate="false" canReturnEarlyAfterIntermediateUpdate="false"/>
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
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="x" valueReference="1" causality="output" variability="continuous" initial="calculated" unit="$x_unit" description="displacement"/>
    <Float64 name="v" valueReference="2" causality="output" variability="continuous" initial="calculated" unit="$v_unit" description="velocity"/>
    <Float64 name="a" valueReference="3" causality="output" variability="continuous" initial="calculated" unit="$a_unit" description="acceleration (depends on F)"/>
    <Float64 name="F" valueReference="4" causality="input" variability="continuous" start="0" unit="$f_unit" description="applied load"/>
    <Float64 name="m" valueReference="5" causality="parameter" variability="fixed" start="1" min="1e-300" unit="$m_unit" description="mass (or inertia)"/>
    <Float64 name="c" valueReference="6" causality="parameter" variability="fixed" start="0.4" unit="$c_unit" description="damping"/>
    <Float64 name="k" valueReference="7" causality="parameter" variability="fixed" start="4" unit="$k_unit" description="stiffness"/>
    <Float64 name="x0" valueReference="8" causality="parameter" variability="fixed" start="0" unit="$x_unit" description="initial displacement"/>
    <Float64 name="v0" valueReference="9" causality="parameter" variability="fixed" start="0" unit="$v_unit" description="initial velocity"/>
    <Float64 name="fail_at_time" valueReference="10" causality="parameter" variability="tunable" start="-1" unit="s" description="doStep fails with fmi3Error past this time (negative: never)"/>
    <Float64 name="terminate_at_time" valueReference="11" causality="parameter" variability="tunable" start="-1" unit="s" description="doStep asks to terminate at this time (negative: never)"/>
    <Int32 name="n_steps" valueReference="100" causality="output" variability="discrete" initial="calculated" description="number of completed steps"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="1" dependencies=""/>
    <Output valueReference="2" dependencies=""/>
    <Output valueReference="3" dependencies="4"/>
    <Output valueReference="100" dependencies=""/>
    <InitialUnknown valueReference="1" dependencies="8"/>
    <InitialUnknown valueReference="2" dependencies="9"/>
    <InitialUnknown valueReference="3" dependencies="4 5 6 7 8 9"/>
    <InitialUnknown valueReference="100" dependencies=""/>
  </ModelStructure>
</fmiModelDescription>
