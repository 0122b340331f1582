<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Controller" guid="{30b43555-93b7-2ab2-e580-22611333adc0}" description="Pointing controller of the solar aerostat: elevation law (4.7.3), pointing geometry (4.4) and azimuth LQR law (4.8.1) of Greenhalgh (2017)" author="aerostat-fmi contributors" version="0.1.0" generationTool="aerostat fmi-export 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="Controller" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false">
  </CoSimulation>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
      <DisplayUnit name="%" factor="100.0"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="V">
      <BaseUnit kg="1" m="2" s="-3" A="-1"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1"/>
    </Unit>
    <Unit name="V/rad">
      <BaseUnit kg="1" m="2" s="-3" A="-1" rad="-1"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
      <DisplayUnit name="rpm" factor="9.549296585513721"/>
    </Unit>
    <Unit name="deg">
      <BaseUnit rad="1" factor="0.017453292519943295"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Angle">
      <Real quantity="Angle" unit="rad" displayUnit="deg"/>
    </SimpleType>
    <SimpleType name="AngularVelocity">
      <Real quantity="AngularVelocity" unit="rad/s" displayUnit="deg/s"/>
    </SimpleType>
    <SimpleType name="Voltage">
      <Real quantity="ElectricPotential" unit="V"/>
    </SimpleType>
    <SimpleType name="Torque">
      <Real quantity="Torque" unit="N.m"/>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Errors: invalid calls, rejected values, failed steps"/>
    <Category name="logStatusWarning" description="Warnings: values clamped or suspicious but accepted"/>
    <Category name="logCalls" description="Every FMI function call with its arguments"/>
    <Category name="logEvents" description="Model events: saturation, mode switches, internal sub-steps"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="10.0" stepSize="0.01"/>
  <ModelVariables>
    <ScalarVariable name="elevation_gain" valueReference="0" description="Gain K on the elevation angle error (Fig 4.16: 1630)" causality="parameter" variability="tunable">
      <Real unit="V/rad" min="0.0" max="1000000.0" start="1630.0"/>
    </ScalarVariable>
    <ScalarVariable name="elevation_voltage_limit" valueReference="1" description="Saturation of the elevation voltage command (4.7.3: 48 V)" causality="parameter" variability="tunable">
      <Real declaredType="Voltage" unit="V" min="0.0" max="1000.0" start="48.0"/>
    </ScalarVariable>
    <ScalarVariable name="elevation_demand" valueReference="2" description="Demanded elevation angle theta_e (pointing_mode 0; start: the operating point&apos;s, physics_core::operating_point)" causality="input" variability="continuous">
      <Real declaredType="Angle" unit="rad" min="-10.0" max="10.0" start="1.331162267"/>
    </ScalarVariable>
    <ScalarVariable name="elevation_measured" valueReference="3" description="Measured elevation angle (from ElevationDrive.angle)" causality="input" variability="continuous">
      <Real declaredType="Angle" unit="rad" min="-1000.0" max="1000.0" start="1.331162267"/>
    </ScalarVariable>
    <ScalarVariable name="elevation_rate_measured" valueReference="4" description="Measured elevation rate (from ElevationDrive.rate; unused by the proportional law)" causality="input" variability="continuous">
      <Real declaredType="AngularVelocity" unit="rad/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="elevation_voltage" valueReference="5" description="Elevation motor voltage command sat(K (demand - measured))" causality="output" variability="continuous">
      <Real declaredType="Voltage" unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="elevation_error" valueReference="6" description="Elevation error demand - measured" causality="output" variability="continuous">
      <Real declaredType="Angle" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="elevation_error_deg" valueReference="7" description="Elevation error in degrees (as plotted in Fig 4.18)" causality="output" variability="continuous">
      <Real unit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="elevation_saturated" valueReference="8" description="True while the voltage command is saturated" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="pointing_mode" valueReference="9" description="0: demands from the inputs elevation_demand, azimuth_demand_input; 1: Sun tracking, demands from the geometry (4.4) on the tracking tolerance (4.5.1)" causality="parameter" variability="fixed">
      <Integer min="0" max="1" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="tracking_tolerance" valueReference="10" description="Pointing tolerance of the azimuth demand near the tether axis (4.5.1: 1.81 deg); 0 = exact demand" causality="parameter" variability="tunable">
      <Real declaredType="Angle" unit="rad" min="0.0" max="0.5" start="0.03159045946109736"/>
    </ScalarVariable>
    <ScalarVariable name="azimuth_K0" valueReference="11" description="Azimuth gain K0 on the azimuth error, N.m/rad (4.8.1: 13.75e6; constrained design 13e6)" causality="parameter" variability="tunable">
      <Real min="0.0" max="1000000000000.0" start="13750000.0"/>
    </ScalarVariable>
    <ScalarVariable name="azimuth_K1" valueReference="12" description="Azimuth gain K1 on the aerostat rate (4.8.1: 75.5e6; constrained design 306e6)" causality="parameter" variability="tunable">
      <Real unit="N.m.s/rad" min="0.0" max="10000000000000.0" start="75500000.0"/>
    </ScalarVariable>
    <ScalarVariable name="torque_saturation" valueReference="13" description="Saturate the azimuth torque demand at torque_limit" causality="parameter" variability="tunable">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="torque_limit" valueReference="14" description="Azimuth torque saturation (4.8.1: 71.5 kN m = 2200 N at 32.5 m)" causality="parameter" variability="tunable">
      <Real declaredType="Torque" unit="N.m" min="0.0" max="1000000000000.0" start="71500.0"/>
    </ScalarVariable>
    <ScalarVariable name="use_tether_input" valueReference="15" description="Use the tether_vector inputs (from Tether); false: fixed_tether_inclination/azimuth" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="fixed_tether_inclination" valueReference="16" description="Inclination of the uppermost tether segment from the vertical when use_tether_input = false (limit condition 27.47 deg, mean wind 15.25 deg)" causality="parameter" variability="fixed">
      <Real declaredType="Angle" unit="rad" min="0.0" max="1.5707963267948966" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fixed_tether_azimuth" valueReference="17" description="Compass direction (clockwise from North) the fixed tether leans towards, i.e. of the aerostat from the anchor (pi = South)" causality="parameter" variability="fixed">
      <Real declaredType="Angle" unit="rad" min="-10.0" max="10.0" start="3.141592653589793"/>
    </ScalarVariable>
    <ScalarVariable name="site_latitude" valueReference="18" description="Geodetic latitude: the celestial pole about which the Sun&apos;s daily path turns, used by the tracking demand near the tether axis" causality="parameter" variability="fixed">
      <Real declaredType="Angle" unit="rad" min="-1.5707963267948966" max="1.5707963267948966" start="0.888896188040712"/>
    </ScalarVariable>
    <ScalarVariable name="sun_min_elevation" valueReference="19" description="Sun tracking starts when the solar elevation reaches this (default: upper limb on the 6 km horizon, -2.752 deg); below it the azimuth is held and the elevation parked" causality="parameter" variability="tunable">
      <Real declaredType="Angle" unit="rad" min="-1.6" max="1.6" start="-0.04803510698149727"/>
    </ScalarVariable>
    <ScalarVariable name="park_elevation" valueReference="20" description="Elevation demand while the Sun is below sun_min_elevation" causality="parameter" variability="tunable">
      <Real declaredType="Angle" unit="rad" min="-10.0" max="10.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sun_azimuth" valueReference="21" description="Solar azimuth, clockwise from North (from Atmosphere.sun_azimuth)" causality="input" variability="continuous">
      <Real declaredType="Angle" unit="rad" min="-10.0" max="10.0" start="3.077315463"/>
    </ScalarVariable>
    <ScalarVariable name="sun_elevation" valueReference="22" description="Solar elevation (from Atmosphere.sun_elevation)" causality="input" variability="continuous">
      <Real declaredType="Angle" unit="rad" min="-1.6" max="1.6" start="1.090293468"/>
    </ScalarVariable>
    <ScalarVariable name="tether_vector_x" valueReference="23" description="Unit vector of the uppermost tether segment, pointing up, global x (North) (from Tether)" causality="input" variability="continuous">
      <Real unit="1" min="-1.5" max="1.5" start="-0.2394834872"/>
    </ScalarVariable>
    <ScalarVariable name="tether_vector_y" valueReference="24" description="Tether unit vector, global y (West)" causality="input" variability="continuous">
      <Real unit="1" min="-1.5" max="1.5" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="tether_vector_z" valueReference="25" description="Tether unit vector, global z (up)" causality="input" variability="continuous">
      <Real unit="1" min="-1.5" max="1.5" start="0.9709004374"/>
    </ScalarVariable>
    <ScalarVariable name="azimuth_measured" valueReference="26" description="Measured azimuth actuation theta_a, right-handed about the tether (from AzimuthDrive.azimuth; any number of turns)" causality="input" variability="continuous">
      <Real declaredType="Angle" unit="rad" start="-3.016172736"/>
    </ScalarVariable>
    <ScalarVariable name="azimuth_rate_measured" valueReference="27" description="Measured azimuth rate (from AzimuthDrive.azimuth_rate)" causality="input" variability="continuous">
      <Real declaredType="AngularVelocity" unit="rad/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="wheel_speed_measured" valueReference="28" description="Measured reaction-wheel speed (from AzimuthDrive.wheel_speed; informational)" causality="input" variability="continuous">
      <Real declaredType="AngularVelocity" unit="rad/s" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="azimuth_demand_input" valueReference="29" description="Demanded azimuth actuation in pointing_mode 0 (start: the operating point&apos;s)" causality="input" variability="continuous">
      <Real declaredType="Angle" unit="rad" start="-3.016172736"/>
    </ScalarVariable>
    <ScalarVariable name="azimuth_demand" valueReference="30" description="Azimuth demand theta_a,d used by the law (unwrapped within pi of azimuth_measured in Sun tracking)" causality="output" variability="continuous">
      <Real declaredType="Angle" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="elevation_demand_used" valueReference="31" description="Elevation demand used by the elevation law (input in mode 0, geometry in mode 1)" causality="output" variability="continuous">
      <Real declaredType="Angle" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="azimuth_error" valueReference="32" description="Azimuth error theta_a - theta_a,d wrapped to (-pi, pi] (first state of x)" causality="output" variability="continuous">
      <Real declaredType="Angle" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="azimuth_error_deg" valueReference="33" description="Azimuth error in degrees (Figs 4.22-4.23)" causality="output" variability="continuous">
      <Real unit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="azimuth_torque_demand" valueReference="34" description="Azimuth torque demand sat(-K x), x = [azimuth_error, azimuth_rate_measured] (to AzimuthDrive.torque_demand)" causality="output" variability="continuous">
      <Real declaredType="Torque" unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="azimuth_torque_saturated" valueReference="35" description="True while the torque demand is saturated" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="pointing_vector_x" valueReference="36" description="Array axis p from the measured actuation angles (eqs 4.10-4.11), global x" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="pointing_vector_y" valueReference="37" description="Array axis p, global y" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="pointing_vector_z" valueReference="38" description="Array axis p, global z" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="pointing_error" valueReference="39" description="Angle between p and the Sun vector s (= beta_s)" causality="output" variability="continuous">
      <Real declaredType="Angle" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="pointing_error_deg" valueReference="40" description="Pointing error in degrees" causality="output" variability="continuous">
      <Real unit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="sun_body_x" valueReference="41" description="Sun unit vector in the body frame (x_b = e x p, y_b = e, z_b = p), x" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="sun_body_y" valueReference="42" description="Sun unit vector in the body frame, y" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="sun_body_z" valueReference="43" description="Sun unit vector in the body frame, z (array axis) = cos beta_s" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="ground_body_x" valueReference="44" description="Downward vertical in the body frame, x" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="ground_body_y" valueReference="45" description="Downward vertical in the body frame, y" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="ground_body_z" valueReference="46" description="Downward vertical in the body frame, z = cos beta_g" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="beta_s" valueReference="47" description="Pointing error beta_s between the array axis and the Sun (to SolarArray.pointing_error)" causality="output" variability="continuous">
      <Real declaredType="Angle" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="beta_g" valueReference="48" description="Angle beta_g between the array axis and the downward vertical (to SolarArray.ground_angle)" causality="output" variability="continuous">
      <Real declaredType="Angle" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="tracking_active" valueReference="49" description="True in Sun tracking while the Sun is above sun_min_elevation" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="exact_azimuth_demand" valueReference="50" description="Exact solution of p = s for the azimuth (no tolerance; for comparison)" causality="output" variability="continuous">
      <Real declaredType="Angle" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="exact_elevation_demand" valueReference="51" description="Exact solution of p = s for the elevation" causality="output" variability="continuous">
      <Real declaredType="Angle" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="tether_inclination" valueReference="52" description="Inclination of the tether vector used, from the vertical" causality="output" variability="continuous">
      <Real declaredType="Angle" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="wheel_only_below" valueReference="53" description="Fig 4.36: demands below this go to the reaction wheel alone (110 N m)" causality="parameter" variability="tunable">
      <Real declaredType="Torque" unit="N.m" min="0.0" max="10000.0" start="110.0"/>
    </ScalarVariable>
    <ScalarVariable name="fans_only_above" valueReference="54" description="Fig 4.36: demands above this go to the fans alone (220 N m); linear blend between" causality="parameter" variability="tunable">
      <Real declaredType="Torque" unit="N.m" min="0.0" max="100000.0" start="220.0"/>
    </ScalarVariable>
    <ScalarVariable name="wheel_unloading_measured" valueReference="55" description="AzimuthDrive.wheel_unloading: while true the fans take the whole demand (4.8.4)" causality="input" variability="discrete">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="wheel_torque_command" valueReference="56" description="Share of the azimuth torque demand given to the reaction wheel (Fig 4.36)" causality="output" variability="continuous">
      <Real declaredType="Torque" unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="fan_torque_command" valueReference="57" description="Share of the azimuth torque demand given to the fans (Fig 4.36)" causality="output" variability="continuous">
      <Real declaredType="Torque" unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="wheel_voltage_command" valueReference="58" description="Reaction-wheel motor voltage for its share at the measured wheel speed (Table 4.6 motor)" causality="output" variability="continuous">
      <Real declaredType="Voltage" unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="fan1_speed_setpoint" valueReference="59" description="Propeller speed set-point of fan 1 (thrust in +azimuth)" causality="output" variability="continuous">
      <Real declaredType="AngularVelocity" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="fan2_speed_setpoint" valueReference="60" description="Propeller speed set-point of fan 2 (thrust in -azimuth)" causality="output" variability="continuous">
      <Real declaredType="AngularVelocity" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="azimuth_gains_from_lqr" valueReference="61" description="At initialisation set azimuth_K0, azimuth_K1 to the LQR gain of J θ̈ = τ for the weights below (4.8.1)" causality="parameter" variability="fixed">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="azimuth_lqr_Q0" valueReference="62" description="LQR weight on the squared azimuth error (4.8.1 initial guess 1e5)" causality="parameter" variability="fixed">
      <Real min="0.0" max="1e30" start="100000.0"/>
    </ScalarVariable>
    <ScalarVariable name="azimuth_lqr_Q1" valueReference="63" description="LQR weight on the squared azimuth rate (4.8.1 initial guess 1e7)" causality="parameter" variability="fixed">
      <Real min="0.0" max="1e30" start="10000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="azimuth_lqr_R" valueReference="64" description="LQR weight on the squared torque (4.8.1 initial guess 1e-9)" causality="parameter" variability="fixed">
      <Real min="0.0" max="1e30" start="1e-9"/>
    </ScalarVariable>
    <ScalarVariable name="azimuth_lqr_inertia" valueReference="65" description="Moment of inertia J of the design model J θ̈ = τ (4.5.1: 3.21e7 kg m²)" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="0.0" max="1000000000000.0" start="32100000.0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="6" dependencies="3 4 22 23 24 25 26 27 30"/>
      <Unknown index="7" dependencies="3 4 22 23 24 25 26 27 30"/>
      <Unknown index="8" dependencies="3 4 22 23 24 25 26 27 30"/>
      <Unknown index="9" dependencies="3 4 22 23 24 25 26 27 30"/>
      <Unknown index="31" dependencies="3 4 22 23 24 25 26 27 30"/>
      <Unknown index="32" dependencies="3 4 22 23 24 25 26 27 30"/>
      <Unknown index="33" dependencies="3 4 22 23 24 25 26 27 30"/>
      <Unknown index="34" dependencies="3 4 22 23 24 25 26 27 30"/>
      <Unknown index="35" dependencies="3 4 22 23 24 25 26 27 28 30"/>
      <Unknown index="36" dependencies="3 4 22 23 24 25 26 27 28 30"/>
      <Unknown index="37" dependencies="4 22 23 24 25 26 27"/>
      <Unknown index="38" dependencies="4 22 23 24 25 26 27"/>
      <Unknown index="39" dependencies="4 22 23 24 25 26 27"/>
      <Unknown index="40" dependencies="4 22 23 24 25 26 27"/>
      <Unknown index="41" dependencies="4 22 23 24 25 26 27"/>
      <Unknown index="42" dependencies="4 22 23 24 25 26 27"/>
      <Unknown index="43" dependencies="4 22 23 24 25 26 27"/>
      <Unknown index="44" dependencies="4 22 23 24 25 26 27"/>
      <Unknown index="45" dependencies="4 22 23 24 25 26 27"/>
      <Unknown index="46" dependencies="4 22 23 24 25 26 27"/>
      <Unknown index="47" dependencies="4 22 23 24 25 26 27"/>
      <Unknown index="48" dependencies="4 22 23 24 25 26 27"/>
      <Unknown index="49" dependencies="4 22 23 24 25 26 27"/>
      <Unknown index="50" dependencies="23"/>
      <Unknown index="51" dependencies="3 4 22 23 24 25 26 27 30"/>
      <Unknown index="52" dependencies="3 4 22 23 24 25 26 27 30"/>
      <Unknown index="53" dependencies="24 25 26"/>
      <Unknown index="57" dependencies="3 4 22 23 24 25 26 27 28 29 30 56"/>
      <Unknown index="58" dependencies="3 4 22 23 24 25 26 27 28 29 30 56"/>
      <Unknown index="59" dependencies="3 4 22 23 24 25 26 27 28 29 30 56"/>
      <Unknown index="60" dependencies="3 4 22 23 24 25 26 27 28 29 30 56"/>
      <Unknown index="61" dependencies="3 4 22 23 24 25 26 27 28 29 30 56"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="6" dependencies="3 4 22 23 24 25 26 27 30"/>
      <Unknown index="7" dependencies="3 4 22 23 24 25 26 27 30"/>
      <Unknown index="8" dependencies="3 4 22 23 24 25 26 27 30"/>
      <Unknown index="9" dependencies="3 4 22 23 24 25 26 27 30"/>
      <Unknown index="31" dependencies="3 4 22 23 24 25 26 27 30"/>
      <Unknown index="32" dependencies="3 4 22 23 24 25 26 27 30"/>
      <Unknown index="33" dependencies="3 4 22 23 24 25 26 27 30"/>
      <Unknown index="34" dependencies="3 4 22 23 24 25 26 27 30"/>
      <Unknown index="35" dependencies="3 4 22 23 24 25 26 27 28 30"/>
      <Unknown index="36" dependencies="3 4 22 23 24 25 26 27 28 30"/>
      <Unknown index="37" dependencies="4 22 23 24 25 26 27"/>
      <Unknown index="38" dependencies="4 22 23 24 25 26 27"/>
      <Unknown index="39" dependencies="4 22 23 24 25 26 27"/>
      <Unknown index="40" dependencies="4 22 23 24 25 26 27"/>
      <Unknown index="41" dependencies="4 22 23 24 25 26 27"/>
      <Unknown index="42" dependencies="4 22 23 24 25 26 27"/>
      <Unknown index="43" dependencies="4 22 23 24 25 26 27"/>
      <Unknown index="44" dependencies="4 22 23 24 25 26 27"/>
      <Unknown index="45" dependencies="4 22 23 24 25 26 27"/>
      <Unknown index="46" dependencies="4 22 23 24 25 26 27"/>
      <Unknown index="47" dependencies="4 22 23 24 25 26 27"/>
      <Unknown index="48" dependencies="4 22 23 24 25 26 27"/>
      <Unknown index="49" dependencies="4 22 23 24 25 26 27"/>
      <Unknown index="50" dependencies="23"/>
      <Unknown index="51" dependencies="3 4 22 23 24 25 26 27 30"/>
      <Unknown index="52" dependencies="3 4 22 23 24 25 26 27 30"/>
      <Unknown index="53" dependencies="24 25 26"/>
      <Unknown index="57" dependencies="3 4 22 23 24 25 26 27 28 29 30 56"/>
      <Unknown index="58" dependencies="3 4 22 23 24 25 26 27 28 29 30 56"/>
      <Unknown index="59" dependencies="3 4 22 23 24 25 26 27 28 29 30 56"/>
      <Unknown index="60" dependencies="3 4 22 23 24 25 26 27 28 29 30 56"/>
      <Unknown index="61" dependencies="3 4 22 23 24 25 26 27 28 29 30 56"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
