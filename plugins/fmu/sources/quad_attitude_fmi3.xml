<?xml version="1.0" encoding="UTF-8"?>
<!-- Template: build.py substitutes $$name placeholders (identifier, token). -->
<fmiModelDescription fmiVersion="3.0" modelName="$model_name" instantiationToken="$guid"
    description="Quadrotor inner loop: PID on the 3-2-1 Euler angles, damped by the body rates, torque = inertia x angular-acceleration command, yaw error wrapped, limits"
    generationTool="vortexhub.plugins.fmu.build" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="$model_identifier" canHandleVariableCommunicationStepSize="true"
      canGetAndSetFMUState="true" canSerializeFMUState="true" hasEventMode="false"
      providesIntermediateUpdate="false" canReturnEarlyAfterIntermediateUpdate="false"/>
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
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="roll_sp" valueReference="1" causality="input" variability="continuous" start="0" unit="rad" description="roll set point"/>
    <Float64 name="pitch_sp" valueReference="2" causality="input" variability="continuous" start="0" unit="rad" description="pitch set point"/>
    <Float64 name="yaw_sp" valueReference="3" causality="input" variability="continuous" start="0" unit="rad" description="yaw set point"/>
    <Float64 name="roll" valueReference="4" causality="input" variability="continuous" start="0" unit="rad" description="roll (vehicle/euler[0])"/>
    <Float64 name="pitch" valueReference="5" causality="input" variability="continuous" start="0" unit="rad" description="pitch (vehicle/euler[1])"/>
    <Float64 name="yaw" valueReference="6" causality="input" variability="continuous" start="0" unit="rad" description="yaw (vehicle/euler[2])"/>
    <Float64 name="p" valueReference="7" causality="input" variability="continuous" start="0" unit="rad/s" description="roll rate (vehicle/omega_B[0])"/>
    <Float64 name="q" valueReference="8" causality="input" variability="continuous" start="0" unit="rad/s" description="pitch rate (vehicle/omega_B[1])"/>
    <Float64 name="r" valueReference="9" causality="input" variability="continuous" start="0" unit="rad/s" description="yaw rate (vehicle/omega_B[2])"/>
    <Float64 name="tau_x" valueReference="10" causality="output" variability="continuous" initial="calculated" unit="N.m" description="roll torque command (body x), limited"/>
    <Float64 name="tau_y" valueReference="11" causality="output" variability="continuous" initial="calculated" unit="N.m" description="pitch torque command (body y), limited"/>
    <Float64 name="tau_z" valueReference="12" causality="output" variability="continuous" initial="calculated" unit="N.m" description="yaw torque command (body z), limited"/>
    <Float64 name="Ixx" valueReference="13" causality="parameter" variability="tunable" start="0.0114" unit="kg.m2" description="roll inertia"/>
    <Float64 name="Iyy" valueReference="14" causality="parameter" variability="tunable" start="0.0114" unit="kg.m2" description="pitch inertia"/>
    <Float64 name="Izz" valueReference="15" causality="parameter" variability="tunable" start="0.0208" unit="kg.m2" description="yaw inertia"/>
    <Float64 name="kp_roll" valueReference="16" causality="parameter" variability="tunable" start="100.0" unit="1/s2" description="roll gain (natural frequency squared)"/>
    <Float64 name="ki_roll" valueReference="17" causality="parameter" variability="tunable" start="20.0" unit="1/s3" description="roll integral gain"/>
    <Float64 name="kd_roll" valueReference="18" causality="parameter" variability="tunable" start="14.0" unit="1/s" description="roll damping on p (2 zeta omega_n)"/>
    <Float64 name="kp_pitch" valueReference="19" causality="parameter" variability="tunable" start="100.0" unit="1/s2" description="pitch gain"/>
    <Float64 name="ki_pitch" valueReference="20" causality="parameter" variability="tunable" start="20.0" unit="1/s3" description="pitch integral gain"/>
    <Float64 name="kd_pitch" valueReference="21" causality="parameter" variability="tunable" start="14.0" unit="1/s" description="pitch damping on q"/>
    <Float64 name="kp_yaw" valueReference="22" causality="parameter" variability="tunable" start="16.0" unit="1/s2" description="yaw gain"/>
    <Float64 name="ki_yaw" valueReference="23" causality="parameter" variability="tunable" start="2.0" unit="1/s3" description="yaw integral gain"/>
    <Float64 name="kd_yaw" valueReference="24" causality="parameter" variability="tunable" start="8.0" unit="1/s" description="yaw damping on r"/>
    <Float64 name="tau_max_x" valueReference="25" causality="parameter" variability="tunable" start="1.0" unit="N.m" description="roll torque limit (+-)"/>
    <Float64 name="tau_max_y" valueReference="26" causality="parameter" variability="tunable" start="1.0" unit="N.m" description="pitch torque limit (+-)"/>
    <Float64 name="tau_max_z" valueReference="27" causality="parameter" variability="tunable" start="0.1" unit="N.m" description="yaw torque limit (+-)"/>
    <Float64 name="int_max" valueReference="28" causality="parameter" variability="tunable" start="5.0" unit="rad/s2" description="limit of each integral term (angular acceleration)"/>
    <Int32 name="n_steps" valueReference="100" causality="output" variability="discrete" initial="calculated" description="number of completed steps"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="10" dependencies="1 4 7"/>
    <Output valueReference="11" dependencies="2 5 8"/>
    <Output valueReference="12" dependencies="3 6 9"/>
    <Output valueReference="100" dependencies=""/>
    <InitialUnknown valueReference="10"/>
    <InitialUnknown valueReference="11"/>
    <InitialUnknown valueReference="12"/>
    <InitialUnknown valueReference="100" dependencies=""/>
  </ModelStructure>
</fmiModelDescription>
