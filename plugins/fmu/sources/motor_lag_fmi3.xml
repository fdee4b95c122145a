<?xml version="1.0" encoding="UTF-8"?>
<!-- Template: build.py substitutes $$name placeholders (identifier, token). -->
<fmiModelDescription fmiVersion="3.0" modelName="$model_name" instantiationToken="$guid"
    description="First-order lag on four rotor speeds, exact over the step with the command held: rpm(t+h) = cmd + (rpm(t) - cmd) exp(-h/tau)"
    generationTool="vortexhub.plugins.fmu.build" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="$model_identifier" canHandleVariableCommunicationStepSize="true"
      canGetAndSetFMUState="true" canSerializeFMUState="true" hasEventMode="false"
      providesIntermediateUpdate="false" canReturnEarlyAfterIntermediateUpdate="false"/>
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
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="rpm_cmd_1" valueReference="1" causality="input" variability="continuous" start="0" unit="rpm" description="rpm command of rotor 1"/>
    <Float64 name="rpm_cmd_2" valueReference="2" causality="input" variability="continuous" start="0" unit="rpm" description="rpm command of rotor 2"/>
    <Float64 name="rpm_cmd_3" valueReference="3" causality="input" variability="continuous" start="0" unit="rpm" description="rpm command of rotor 3"/>
    <Float64 name="rpm_cmd_4" valueReference="4" causality="input" variability="continuous" start="0" unit="rpm" description="rpm command of rotor 4"/>
    <Float64 name="rpm_1" valueReference="5" causality="output" variability="continuous" initial="calculated" unit="rpm" description="rpm of rotor 1"/>
    <Float64 name="rpm_2" valueReference="6" causality="output" variability="continuous" initial="calculated" unit="rpm" description="rpm of rotor 2"/>
    <Float64 name="rpm_3" valueReference="7" causality="output" variability="continuous" initial="calculated" unit="rpm" description="rpm of rotor 3"/>
    <Float64 name="rpm_4" valueReference="8" causality="output" variability="continuous" initial="calculated" unit="rpm" description="rpm of rotor 4"/>
    <Float64 name="tau" valueReference="9" causality="parameter" variability="fixed" start="0.05" unit="s" description="time constant (0: the command is reached in one step)"/>
    <Float64 name="rpm_start" valueReference="10" causality="parameter" variability="fixed" start="0.0" unit="rpm" description="rpm of every rotor at the start"/>
    <Int32 name="n_steps" valueReference="100" causality="output" variability="discrete" initial="calculated" description="number of completed steps"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="5" dependencies=""/>
    <Output valueReference="6" dependencies=""/>
    <Output valueReference="7" dependencies=""/>
    <Output valueReference="8" dependencies=""/>
    <Output valueReference="100" dependencies=""/>
    <InitialUnknown valueReference="5"/>
    <InitialUnknown valueReference="6"/>
    <InitialUnknown valueReference="7"/>
    <InitialUnknown valueReference="8"/>
    <InitialUnknown valueReference="100" dependencies=""/>
  </ModelStructure>
</fmiModelDescription>
