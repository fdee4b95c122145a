<?xml version="1.0" encoding="UTF-8"?>
<!-- Template: build.py substitutes $$name placeholders (identifier, token). -->
<fmiModelDescription fmiVersion="3.0" modelName="$model_name" instantiationToken="$guid"
    description="Quadrotor X mixer (PX4 quad X numbering): thrust and body torques to four rpm commands through the inverse allocation matrix, thrusts >= 0, rpm limits"
    generationTool="vortexhub.plugins.fmu.build" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="$model_identifier" canHandleVariableCommunicationStepSize="true"
      canGetAndSetFMUState="true" canSerializeFMUState="true" hasEventMode="false"
      providesIntermediateUpdate="false" canReturnEarlyAfterIntermediateUpdate="false"/>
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
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="thrust" valueReference="1" causality="input" variability="continuous" start="0" unit="N" description="collective thrust command along -z_B"/>
    <Float64 name="tau_x" valueReference="2" causality="input" variability="continuous" start="0" unit="N.m" description="roll torque command (body x)"/>
    <Float64 name="tau_y" valueReference="3" causality="input" variability="continuous" start="0" unit="N.m" description="pitch torque command (body y)"/>
    <Float64 name="tau_z" valueReference="4" causality="input" variability="continuous" start="0" unit="N.m" description="yaw torque command (body z)"/>
    <Float64 name="rpm_1" valueReference="5" causality="output" variability="continuous" initial="calculated" unit="rpm" description="rpm command of rotor 1"/>
    <Float64 name="rpm_2" valueReference="6" causality="output" variability="continuous" initial="calculated" unit="rpm" description="rpm command of rotor 2"/>
    <Float64 name="rpm_3" valueReference="7" causality="output" variability="continuous" initial="calculated" unit="rpm" description="rpm command of rotor 3"/>
    <Float64 name="rpm_4" valueReference="8" causality="output" variability="continuous" initial="calculated" unit="rpm" description="rpm command of rotor 4"/>
    <Float64 name="thrust_1" valueReference="9" causality="output" variability="continuous" initial="calculated" unit="N" description="thrust of rotor 1 at its rpm command, k_T rpm^2"/>
    <Float64 name="thrust_2" valueReference="10" causality="output" variability="continuous" initial="calculated" unit="N" description="thrust of rotor 2 at its rpm command, k_T rpm^2"/>
    <Float64 name="thrust_3" valueReference="11" causality="output" variability="continuous" initial="calculated" unit="N" description="thrust of rotor 3 at its rpm command, k_T rpm^2"/>
    <Float64 name="thrust_4" valueReference="12" causality="output" variability="continuous" initial="calculated" unit="N" description="thrust of rotor 4 at its rpm command, k_T rpm^2"/>
    <Float64 name="arm_length" valueReference="13" causality="parameter" variability="tunable" start="0.225" unit="m" description="distance of every rotor hub from the centre"/>
    <Float64 name="arm_angle" valueReference="14" causality="parameter" variability="tunable" start="0.7853981633974483" unit="rad" description="angle of the front-right arm from the body x axis (pi/4: square X)"/>
    <Float64 name="k_T" valueReference="15" causality="parameter" variability="tunable" start="8.13e-08" unit="N/rpm2" description="thrust coefficient: T = k_T rpm^2"/>
    <Float64 name="k_Q" valueReference="16" causality="parameter" variability="tunable" start="1.1e-09" unit="N.m/rpm2" description="torque coefficient: Q = k_Q rpm^2"/>
    <Float64 name="rpm_min" valueReference="17" causality="parameter" variability="tunable" start="0.0" unit="rpm" description="lower rpm limit"/>
    <Float64 name="rpm_max" valueReference="18" causality="parameter" variability="tunable" start="9000.0" unit="rpm" description="upper rpm limit"/>
    <Int32 name="n_saturated" valueReference="100" causality="output" variability="discrete" initial="calculated" description="rotors whose rpm was clipped (T_i below 0 or an rpm limit)"/>
    <Int32 name="dir_1" valueReference="101" causality="parameter" variability="fixed" start="1" description="rotation sense of rotor 1: +1 CCW seen from above (angular velocity along -z_B), -1 CW"/>
    <Int32 name="dir_2" valueReference="102" causality="parameter" variability="fixed" start="1" description="rotation sense of rotor 2: +1 CCW seen from above (angular velocity along -z_B), -1 CW"/>
    <Int32 name="dir_3" valueReference="103" causality="parameter" variability="fixed" start="-1" description="rotation sense of rotor 3: +1 CCW seen from above (angular velocity along -z_B), -1 CW"/>
    <Int32 name="dir_4" valueReference="104" causality="parameter" variability="fixed" start="-1" description="rotation sense of rotor 4: +1 CCW seen from above (angular velocity along -z_B), -1 CW"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="5" dependencies="1 2 3 4"/>
    <Output valueReference="6" dependencies="1 2 3 4"/>
    <Output valueReference="7" dependencies="1 2 3 4"/>
    <Output valueReference="8" dependencies="1 2 3 4"/>
    <Output valueReference="9" dependencies="1 2 3 4"/>
    <Output valueReference="10" dependencies="1 2 3 4"/>
    <Output valueReference="11" dependencies="1 2 3 4"/>
    <Output valueReference="12" dependencies="1 2 3 4"/>
    <Output valueReference="100" dependencies="1 2 3 4"/>
    <InitialUnknown valueReference="5"/>
    <InitialUnknown valueReference="6"/>
    <InitialUnknown valueReference="7"/>
    <InitialUnknown valueReference="8"/>
    <InitialUnknown valueReference="9"/>
    <InitialUnknown valueReference="10"/>
    <InitialUnknown valueReference="11"/>
    <InitialUnknown valueReference="12"/>
    <InitialUnknown valueReference="100"/>
  </ModelStructure>
</fmiModelDescription>
