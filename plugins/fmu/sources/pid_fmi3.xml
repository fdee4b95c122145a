<?xml version="1.0" encoding="UTF-8"?>
<!-- Template: build.py substitutes $$name placeholders (identifier, token). -->
<fmiModelDescription fmiVersion="3.0" modelName="$model_name" instantiationToken="$guid"
    description="Discrete PID sampled at the communication points (output held one step)"
    generationTool="vortexhub.plugins.fmu.build" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="$model_identifier" canHandleVariableCommunicationStepSize="true"
      canGetAndSetFMUState="true" canSerializeFMUState="true" hasEventMode="false"
      providesIntermediateUpdate="false" canReturnEarlyAfterIntermediateUpdate="false"/>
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
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="setpoint" valueReference="1" causality="input" variability="continuous" start="0" description="set point r"/>
    <Float64 name="measurement" valueReference="2" causality="input" variability="continuous" start="0" description="measured value y"/>
    <Float64 name="u" valueReference="3" causality="output" variability="discrete" initial="calculated" description="command, held over the next step"/>
    <Float64 name="kp" valueReference="4" causality="parameter" variability="tunable" start="1" description="proportional gain"/>
    <Float64 name="ki" valueReference="5" causality="parameter" variability="tunable" start="0" description="integral gain [1/s]"/>
    <Float64 name="kd" valueReference="6" causality="parameter" variability="tunable" start="0" description="derivative gain [s]"/>
    <Float64 name="u_min" valueReference="7" causality="parameter" variability="tunable" start="-1e30" description="lower output limit"/>
    <Float64 name="u_max" valueReference="8" causality="parameter" variability="tunable" start="1e30" description="upper output limit"/>
    <Float64 name="u_start" valueReference="9" causality="parameter" variability="fixed" start="0" description="output before the first step and while disabled"/>
    <Float64 name="fail_at_time" valueReference="10" causality="parameter" variability="tunable" start="-1" unit="s" description="doStep fails with fmi3Error past this time (negative: never)"/>
    <Float64 name="terminate_at_time" valueReference="11" causality="parameter" variability="tunable" start="-1" unit="s" description="doStep asks to terminate at this time (negative: never)"/>
    <Int32 name="n_steps" valueReference="100" causality="output" variability="discrete" initial="calculated" description="number of completed steps"/>
    <Boolean name="enable" valueReference="200" causality="input" variability="discrete" start="true" description="false: output u_start, integrator held"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="3" dependencies=""/>
    <Output valueReference="100" dependencies=""/>
    <InitialUnknown valueReference="3" dependencies="9"/>
    <InitialUnknown valueReference="100" dependencies=""/>
  </ModelStructure>
</fmiModelDescription>
