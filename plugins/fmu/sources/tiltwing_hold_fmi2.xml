<?xml version="1.0" encoding="UTF-8"?>
<!-- Template: build.py substitutes $$name placeholders (identifier, guid). -->
<fmiModelDescription fmiVersion="2.0" modelName="$model_name" guid="$guid"
    description="Tilt-wing altitude and pitch-attitude hold around a feed-forward schedule: PID loops to a vertical force and a pitch moment, allocated to the two rotor systems' speeds (hover) and the two wings' tilts (cruise) by a dynamic-pressure-weighted least norm"
    generationTool="vortexhub.plugins.fmu.build" variableNamingConvention="flat"
    numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="$model_identifier" canHandleVariableCommunicationStepSize="true"
      canGetAndSetFMUstate="true" canSerializeFMUstate="true"
      canNotUseMemoryManagementFunctions="true"/>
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
    <!-- 1 --><ScalarVariable name="z_sp" valueReference="1" causality="input" variability="continuous" description="altitude set point, down (NED)"><Real unit="m" start="0"/></ScalarVariable>
    <!-- 2 --><ScalarVariable name="z" valueReference="2" causality="input" variability="continuous" description="position, down (NED)"><Real unit="m" start="0"/></ScalarVariable>
    <!-- 3 --><ScalarVariable name="vz" valueReference="3" causality="input" variability="continuous" description="velocity, down (NED)"><Real unit="m/s" start="0"/></ScalarVariable>
    <!-- 4 --><ScalarVariable name="pitch_sp" valueReference="4" causality="input" variability="continuous" description="pitch attitude set point"><Real unit="rad" start="0"/></ScalarVariable>
    <!-- 5 --><ScalarVariable name="pitch" valueReference="5" causality="input" variability="continuous" description="pitch attitude (3-2-1 Euler)"><Real unit="rad" start="0"/></ScalarVariable>
    <!-- 6 --><ScalarVariable name="q" valueReference="6" causality="input" variability="continuous" description="pitch rate (body y)"><Real unit="rad/s" start="0"/></ScalarVariable>
    <!-- 7 --><ScalarVariable name="airspeed" valueReference="7" causality="input" variability="continuous" description="true airspeed (the wings' dynamic pressure)"><Real unit="m/s" start="0"/></ScalarVariable>
    <!-- 8 --><ScalarVariable name="tilt_ff_main" valueReference="8" causality="input" variability="continuous" description="feed-forward tilt of the main (rear) system"><Real unit="rad" start="1.5707963267948966"/></ScalarVariable>
    <!-- 9 --><ScalarVariable name="tilt_ff_tandem" valueReference="9" causality="input" variability="continuous" description="feed-forward tilt of the tandem (front) system"><Real unit="rad" start="1.5707963267948966"/></ScalarVariable>
    <!-- 10 --><ScalarVariable name="rpm_ff_main" valueReference="10" causality="input" variability="continuous" description="feed-forward rotor speed of the main system"><Real unit="rpm" start="1000"/></ScalarVariable>
    <!-- 11 --><ScalarVariable name="rpm_ff_tandem" valueReference="11" causality="input" variability="continuous" description="feed-forward rotor speed of the tandem system"><Real unit="rpm" start="750"/></ScalarVariable>
    <!-- 12 --><ScalarVariable name="rho" valueReference="12" causality="input" variability="continuous" description="air density"><Real unit="kg/m3" start="1.225"/></ScalarVariable>
    <!-- 13 --><ScalarVariable name="rpm_main" valueReference="13" causality="output" variability="continuous" initial="calculated" description="rotor speed command of the main system"><Real unit="rpm"/></ScalarVariable>
    <!-- 14 --><ScalarVariable name="rpm_tandem" valueReference="14" causality="output" variability="continuous" initial="calculated" description="rotor speed command of the tandem system"><Real unit="rpm"/></ScalarVariable>
    <!-- 15 --><ScalarVariable name="tilt_main" valueReference="15" causality="output" variability="continuous" initial="calculated" description="tilt command of the main system (feed-forward + correction)"><Real unit="rad"/></ScalarVariable>
    <!-- 16 --><ScalarVariable name="tilt_tandem" valueReference="16" causality="output" variability="continuous" initial="calculated" description="tilt command of the tandem system (feed-forward + correction)"><Real unit="rad"/></ScalarVariable>
    <!-- 17 --><ScalarVariable name="force_up_cmd" valueReference="17" causality="output" variability="continuous" initial="calculated" description="vertical force asked of the effectors (above the feed-forward)"><Real unit="N"/></ScalarVariable>
    <!-- 18 --><ScalarVariable name="moment_cmd" valueReference="18" causality="output" variability="continuous" initial="calculated" description="pitch moment asked of the effectors"><Real unit="N.m"/></ScalarVariable>
    <!-- 19 --><ScalarVariable name="mass" valueReference="19" causality="parameter" variability="tunable" initial="exact" description="vehicle mass"><Real unit="kg" start="130.0"/></ScalarVariable>
    <!-- 20 --><ScalarVariable name="Iyy" valueReference="20" causality="parameter" variability="tunable" initial="exact" description="pitch moment of inertia"><Real unit="kg.m2" start="290.0"/></ScalarVariable>
    <!-- 21 --><ScalarVariable name="g" valueReference="21" causality="parameter" variability="tunable" initial="exact" description="gravitational acceleration"><Real unit="m/s2" start="9.80665"/></ScalarVariable>
    <!-- 22 --><ScalarVariable name="kp_z" valueReference="22" causality="parameter" variability="tunable" initial="exact" description="altitude gain: up acceleration per metre below the set point"><Real unit="1/s2" start="4.0"/></ScalarVariable>
    <!-- 23 --><ScalarVariable name="ki_z" valueReference="23" causality="parameter" variability="tunable" initial="exact" description="altitude integral gain"><Real unit="1/s3" start="1.0"/></ScalarVariable>
    <!-- 24 --><ScalarVariable name="kd_z" valueReference="24" causality="parameter" variability="tunable" initial="exact" description="altitude damping on the down velocity"><Real unit="1/s" start="3.6"/></ScalarVariable>
    <!-- 25 --><ScalarVariable name="kp_pitch" valueReference="25" causality="parameter" variability="tunable" initial="exact" description="pitch gain: angular acceleration per radian of error"><Real unit="1/s2" start="16.0"/></ScalarVariable>
    <!-- 26 --><ScalarVariable name="ki_pitch" valueReference="26" causality="parameter" variability="tunable" initial="exact" description="pitch integral gain"><Real unit="1/s3" start="4.0"/></ScalarVariable>
    <!-- 27 --><ScalarVariable name="kd_pitch" valueReference="27" causality="parameter" variability="tunable" initial="exact" description="pitch-rate damping"><Real unit="1/s" start="6.4"/></ScalarVariable>
    <!-- 28 --><ScalarVariable name="kT_hover_main" valueReference="28" causality="parameter" variability="tunable" initial="exact" description="main rotor thrust / rpm^2 at tilt 90 deg (hover)"><Real unit="N/rpm2" start="4.0e-4"/></ScalarVariable>
    <!-- 29 --><ScalarVariable name="kT_cruise_main" valueReference="29" causality="parameter" variability="tunable" initial="exact" description="main rotor thrust / rpm^2 at tilt 0 (cruise)"><Real unit="N/rpm2" start="8.0e-5"/></ScalarVariable>
    <!-- 30 --><ScalarVariable name="kT_hover_tandem" valueReference="30" causality="parameter" variability="tunable" initial="exact" description="tandem rotor thrust / rpm^2 in hover"><Real unit="N/rpm2" start="4.0e-4"/></ScalarVariable>
    <!-- 31 --><ScalarVariable name="kT_cruise_tandem" valueReference="31" causality="parameter" variability="tunable" initial="exact" description="tandem rotor thrust / rpm^2 in cruise"><Real unit="N/rpm2" start="5.0e-5"/></ScalarVariable>
    <!-- 32 --><ScalarVariable name="rotors_per_system" valueReference="32" causality="parameter" variability="tunable" initial="exact" description="rotors of each system (the same speed)"><Real start="2.0"/></ScalarVariable>
    <!-- 33 --><ScalarVariable name="x_main" valueReference="33" causality="parameter" variability="tunable" initial="exact" description="main hinge, x_B from the CG"><Real unit="m" start="-1.629"/></ScalarVariable>
    <!-- 34 --><ScalarVariable name="z_main" valueReference="34" causality="parameter" variability="tunable" initial="exact" description="main hinge, z_B from the CG"><Real unit="m" start="-0.79"/></ScalarVariable>
    <!-- 35 --><ScalarVariable name="x_tandem" valueReference="35" causality="parameter" variability="tunable" initial="exact" description="tandem hinge, x_B from the CG"><Real unit="m" start="2.897"/></ScalarVariable>
    <!-- 36 --><ScalarVariable name="z_tandem" valueReference="36" causality="parameter" variability="tunable" initial="exact" description="tandem hinge, z_B from the CG"><Real unit="m" start="0.62"/></ScalarVariable>
    <!-- 37 --><ScalarVariable name="CLa_S_main" valueReference="37" causality="parameter" variability="tunable" initial="exact" description="main wing lift slope times area (per radian)"><Real unit="m2" start="22.7"/></ScalarVariable>
    <!-- 38 --><ScalarVariable name="CLa_S_tandem" valueReference="38" causality="parameter" variability="tunable" initial="exact" description="tandem wing lift slope times area (per radian)"><Real unit="m2" start="18.8"/></ScalarVariable>
    <!-- 39 --><ScalarVariable name="thrust_weight" valueReference="39" causality="parameter" variability="tunable" initial="exact" description="allocation weight of a thrust change, per newton of feed-forward thrust"><Real start="1.0"/></ScalarVariable>
    <!-- 40 --><ScalarVariable name="tilt_scale" valueReference="40" causality="parameter" variability="tunable" initial="exact" description="allocation weight of a tilt change"><Real unit="rad" start="0.1"/></ScalarVariable>
    <!-- 41 --><ScalarVariable name="tilt_authority" valueReference="41" causality="parameter" variability="tunable" initial="exact" description="largest tilt correction"><Real unit="rad" start="0.174532925199433"/></ScalarVariable>
    <!-- 42 --><ScalarVariable name="rpm_min" valueReference="42" causality="parameter" variability="tunable" initial="exact" description="lowest rotor speed command"><Real unit="rpm" start="100.0"/></ScalarVariable>
    <!-- 43 --><ScalarVariable name="rpm_max" valueReference="43" causality="parameter" variability="tunable" initial="exact" description="highest rotor speed command"><Real unit="rpm" start="1500.0"/></ScalarVariable>
    <!-- 44 --><ScalarVariable name="a_int_max" valueReference="44" causality="parameter" variability="tunable" initial="exact" description="limit of the altitude integral term"><Real unit="m/s2" start="3.0"/></ScalarVariable>
    <!-- 45 --><ScalarVariable name="alpha_int_max" valueReference="45" causality="parameter" variability="tunable" initial="exact" description="limit of the pitch integral term"><Real unit="rad/s2" start="2.0"/></ScalarVariable>
    <!-- 46 --><ScalarVariable name="rpm_tau" valueReference="46" causality="parameter" variability="tunable" initial="exact" description="time constant of the rotor-speed corrections (0: no lag)"><Real unit="s" start="0.05"/></ScalarVariable>
    <!-- 47 --><ScalarVariable name="tilt_tau" valueReference="47" causality="parameter" variability="tunable" initial="exact" description="time constant of the tilt corrections (0: no lag)"><Real unit="s" start="0.05"/></ScalarVariable>
    <!-- 48 --><ScalarVariable name="setpoint_rate_weight" valueReference="48" causality="parameter" variability="tunable" initial="exact" description="weight of the pitch set point's rate in the damping term (0: damping on q only)"><Real start="1.0"/></ScalarVariable>
    <!-- 49 --><ScalarVariable name="n_steps" valueReference="100" causality="output" variability="discrete" initial="calculated" description="number of completed steps"><Integer/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="13" dependencies="1 2 3 4 5 6 7 8 9 10 11 12"/>
      <Unknown index="14" dependencies="1 2 3 4 5 6 7 8 9 10 11 12"/>
      <Unknown index="15" dependencies="1 2 3 4 5 6 7 8 9 10 11 12"/>
      <Unknown index="16" dependencies="1 2 3 4 5 6 7 8 9 10 11 12"/>
      <Unknown index="17" dependencies="1 2 3 4 5 6 7 8 9 10 11 12"/>
      <Unknown index="18" dependencies="1 2 3 4 5 6 7 8 9 10 11 12"/>
      <Unknown index="49" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="49" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
