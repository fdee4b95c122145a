<?xml version="1.0" encoding="UTF-8"?>
<!-- Template: build.py substitutes $$name placeholders (identifier, token). -->
<fmiModelDescription fmiVersion="3.0" modelName="$model_name" instantiationToken="$guid"
    description="Tilt-wing altitude and pitch-attitude hold around a feed-forward schedule: PID loops to a vertical force and a pitch moment, allocated to the two rotor systems' speeds (hover) and the two wings' tilts (cruise) by a dynamic-pressure-weighted least norm"
    generationTool="vortexhub.plugins.fmu.build" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="$model_identifier" canHandleVariableCommunicationStepSize="true"
      canGetAndSetFMUState="true" canSerializeFMUState="true" hasEventMode="false"
      providesIntermediateUpdate="false" canReturnEarlyAfterIntermediateUpdate="false"/>
  <UnitDefinitions>
    <Unit name="1/s"><BaseUnit s="-1"/></Unit>
    <Unit name="1/s2"><BaseUnit s="-2"/></Unit>
    <Unit name="1/s3"><BaseUnit s="-3"/></Unit>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="N.m"><BaseUnit kg="1" m="2" s="-2"/></Unit>
    <Unit name="N/rpm2"><BaseUnit kg="1" m="1" rad="-2" factor="91.18906528149177"/></Unit>
    <Unit name="kg"><BaseUnit kg="1"/></Unit>
    <Unit name="kg.m2"><BaseUnit kg="1" m="2"/></Unit>
    <Unit name="kg/m3"><BaseUnit kg="1" m="-3"/></Unit>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
    <Unit name="m2"><BaseUnit m="2"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/></Unit>
    <Unit name="rad/s"><BaseUnit rad="1" s="-1"/></Unit>
    <Unit name="rad/s2"><BaseUnit rad="1" s="-2"/></Unit>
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
    <Float64 name="z_sp" valueReference="1" causality="input" variability="continuous" start="0" unit="m" description="altitude set point, down (NED)"/>
    <Float64 name="z" valueReference="2" causality="input" variability="continuous" start="0" unit="m" description="position, down (NED)"/>
    <Float64 name="vz" valueReference="3" causality="input" variability="continuous" start="0" unit="m/s" description="velocity, down (NED)"/>
    <Float64 name="pitch_sp" valueReference="4" causality="input" variability="continuous" start="0" unit="rad" description="pitch attitude set point"/>
    <Float64 name="pitch" valueReference="5" causality="input" variability="continuous" start="0" unit="rad" description="pitch attitude (3-2-1 Euler)"/>
    <Float64 name="q" valueReference="6" causality="input" variability="continuous" start="0" unit="rad/s" description="pitch rate (body y)"/>
    <Float64 name="airspeed" valueReference="7" causality="input" variability="continuous" start="0" unit="m/s" description="true airspeed (the wings' dynamic pressure)"/>
    <Float64 name="tilt_ff_main" valueReference="8" causality="input" variability="continuous" start="1.5707963267948966" unit="rad" description="feed-forward tilt of the main (rear) system"/>
    <Float64 name="tilt_ff_tandem" valueReference="9" causality="input" variability="continuous" start="1.5707963267948966" unit="rad" description="feed-forward tilt of the tandem (front) system"/>
    <Float64 name="rpm_ff_main" valueReference="10" causality="input" variability="continuous" start="1000" unit="rpm" description="feed-forward rotor speed of the main system"/>
    <Float64 name="rpm_ff_tandem" valueReference="11" causality="input" variability="continuous" start="750" unit="rpm" description="feed-forward rotor speed of the tandem system"/>
    <Float64 name="rho" valueReference="12" causality="input" variability="continuous" start="1.225" unit="kg/m3" description="air density"/>
    <Float64 name="rpm_main" valueReference="13" causality="output" variability="continuous" initial="calculated" unit="rpm" description="rotor speed command of the main system"/>
    <Float64 name="rpm_tandem" valueReference="14" causality="output" variability="continuous" initial="calculated" unit="rpm" description="rotor speed command of the tandem system"/>
    <Float64 name="tilt_main" valueReference="15" causality="output" variability="continuous" initial="calculated" unit="rad" description="tilt command of the main system (feed-forward + correction)"/>
    <Float64 name="tilt_tandem" valueReference="16" causality="output" variability="continuous" initial="calculated" unit="rad" description="tilt command of the tandem system (feed-forward + correction)"/>
    <Float64 name="force_up_cmd" valueReference="17" causality="output" variability="continuous" initial="calculated" unit="N" description="vertical force asked of the effectors (above the feed-forward)"/>
    <Float64 name="moment_cmd" valueReference="18" causality="output" variability="continuous" initial="calculated" unit="N.m" description="pitch moment asked of the effectors"/>
    <Float64 name="mass" valueReference="19" causality="parameter" variability="tunable" start="130.0" unit="kg" description="vehicle mass"/>
    <Float64 name="Iyy" valueReference="20" causality="parameter" variability="tunable" start="290.0" unit="kg.m2" description="pitch moment of inertia"/>
    <Float64 name="g" valueReference="21" causality="parameter" variability="tunable" start="9.80665" unit="m/s2" description="gravitational acceleration"/>
    <Float64 name="kp_z" valueReference="22" causality="parameter" variability="tunable" start="4.0" unit="1/s2" description="altitude gain: up acceleration per metre below the set point"/>
    <Float64 name="ki_z" valueReference="23" causality="parameter" variability="tunable" start="1.0" unit="1/s3" description="altitude integral gain"/>
    <Float64 name="kd_z" valueReference="24" causality="parameter" variability="tunable" start="3.6" unit="1/s" description="altitude damping on the down velocity"/>
    <Float64 name="kp_pitch" valueReference="25" causality="parameter" variability="tunable" start="16.0" unit="1/s2" description="pitch gain: angular acceleration per radian of error"/>
    <Float64 name="ki_pitch" valueReference="26" causality="parameter" variability="tunable" start="4.0" unit="1/s3" description="pitch integral gain"/>
    <Float64 name="kd_pitch" valueReference="27" causality="parameter" variability="tunable" start="6.4" unit="1/s" description="pitch-rate damping"/>
    <Float64 name="kT_hover_main" valueReference="28" causality="parameter" variability="tunable" start="4.0e-4" unit="N/rpm2" description="main rotor thrust / rpm^2 at tilt 90 deg (hover)"/>
    <Float64 name="kT_cruise_main" valueReference="29" causality="parameter" variability="tunable" start="8.0e-5" unit="N/rpm2" description="main rotor thrust / rpm^2 at tilt 0 (cruise)"/>
    <Float64 name="kT_hover_tandem" valueReference="30" causality="parameter" variability="tunable" start="4.0e-4" unit="N/rpm2" description="tandem rotor thrust / rpm^2 in hover"/>
    <Float64 name="kT_cruise_tandem" valueReference="31" causality="parameter" variability="tunable" start="5.0e-5" unit="N/rpm2" description="tandem rotor thrust / rpm^2 in cruise"/>
    <Float64 name="rotors_per_system" valueReference="32" causality="parameter" variability="tunable" start="2.0" description="rotors of each system (the same speed)"/>
    <Float64 name="x_main" valueReference="33" causality="parameter" variability="tunable" start="-1.629" unit="m" description="main hinge, x_B from the CG"/>
    <Float64 name="z_main" valueReference="34" causality="parameter" variability="tunable" start="-0.79" unit="m" description="main hinge, z_B from the CG"/>
    <Float64 name="x_tandem" valueReference="35" causality="parameter" variability="tunable" start="2.897" unit="m" description="tandem hinge, x_B from the CG"/>
    <Float64 name="z_tandem" valueReference="36" causality="parameter" variability="tunable" start="0.62" unit="m" description="tandem hinge, z_B from the CG"/>
    <Float64 name="CLa_S_main" valueReference="37" causality="parameter" variability="tunable" start="22.7" unit="m2" description="main wing lift slope times area (per radian)"/>
    <Float64 name="CLa_S_tandem" valueReference="38" causality="parameter" variability="tunable" start="18.8" unit="m2" description="tandem wing lift slope times area (per radian)"/>
    <Float64 name="thrust_weight" valueReference="39" causality="parameter" variability="tunable" start="1.0" description="allocation weight of a thrust change, per newton of feed-forward thrust"/>
    <Float64 name="tilt_scale" valueReference="40" causality="parameter" variability="tunable" start="0.1" unit="rad" description="allocation weight of a tilt change"/>
    <Float64 name="tilt_authority" valueReference="41" causality="parameter" variability="tunable" start="0.174532925199433" unit="rad" description="largest tilt correction"/>
    <Float64 name="rpm_min" valueReference="42" causality="parameter" variability="tunable" start="100.0" unit="rpm" description="lowest rotor speed command"/>
    <Float64 name="rpm_max" valueReference="43" causality="parameter" variability="tunable" start="1500.0" unit="rpm" description="highest rotor speed command"/>
    <Float64 name="a_int_max" valueReference="44" causality="parameter" variability="tunable" start="3.0" unit="m/s2" description="limit of the altitude integral term"/>
    <Float64 name="alpha_int_max" valueReference="45" causality="parameter" variability="tunable" start="2.0" unit="rad/s2" description="limit of the pitch integral term"/>
    <Float64 name="rpm_tau" valueReference="46" causality="parameter" variability="tunable" start="0.05" unit="s" description="time constant of the rotor-speed corrections (0: no lag)"/>
    <Float64 name="tilt_tau" valueReference="47" causality="parameter" variability="tunable" start="0.05" unit="s" description="time constant of the tilt corrections (0: no lag)"/>
    <Float64 name="setpoint_rate_weight" valueReference="48" causality="parameter" variability="tunable" start="1.0" description="weight of the pitch set point's rate in the damping term (0: damping on q only)"/>
    <Int32 name="n_steps" valueReference="100" causality="output" variability="discrete" initial="calculated" description="number of completed steps"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="13" dependencies="1 2 3 4 5 6 7 8 9 10 11 12"/>
    <Output valueReference="14" dependencies="1 2 3 4 5 6 7 8 9 10 11 12"/>
    <Output valueReference="15" dependencies="1 2 3 4 5 6 7 8 9 10 11 12"/>
    <Output valueReference="16" dependencies="1 2 3 4 5 6 7 8 9 10 11 12"/>
    <Output valueReference="17" dependencies="1 2 3 4 5 6 7 8 9 10 11 12"/>
    <Output valueReference="18" dependencies="1 2 3 4 5 6 7 8 9 10 11 12"/>
    <Output valueReference="100" dependencies=""/>
    <InitialUnknown valueReference="13"/>
    <InitialUnknown valueReference="14"/>
    <InitialUnknown valueReference="15"/>
    <InitialUnknown valueReference="16"/>
    <InitialUnknown valueReference="17"/>
    <InitialUnknown valueReference="18"/>
    <InitialUnknown valueReference="100" dependencies=""/>
  </ModelStructure>
</fmiModelDescription>
