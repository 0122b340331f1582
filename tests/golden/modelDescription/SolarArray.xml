<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="SolarArray" guid="{73767475-a9e8-fe28-9462-372274602d50}" description="Solar array on the 32.5 m aerostat (Greenhalgh 2017 ch. 3, App. A, eq 5.42): spherical cap or stepped array, pointing error, direct, diffuse and ground-reflected power, cell temperature" author="aerostat-fmi contributors" version="0.1.0" generationTool="aerostat fmi-export 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="SolarArray" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false">
  </CoSimulation>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
      <DisplayUnit name="%" factor="100.0"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="km" factor="0.001"/>
    </Unit>
    <Unit name="m2">
      <BaseUnit m="2"/>
    </Unit>
    <Unit name="K">
      <BaseUnit K="1"/>
      <DisplayUnit name="degC" factor="1.0" offset="-273.15"/>
    </Unit>
    <Unit name="1/K">
      <BaseUnit K="-1"/>
    </Unit>
    <Unit name="W">
      <BaseUnit kg="1" m="2" s="-3"/>
      <DisplayUnit name="kW" factor="0.001"/>
    </Unit>
    <Unit name="J">
      <BaseUnit kg="1" m="2" s="-2"/>
      <DisplayUnit name="kWh" factor="2.7777777777777776e-7"/>
    </Unit>
    <Unit name="W/m2">
      <BaseUnit kg="1" s="-3"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Angle">
      <Real quantity="Angle" unit="rad" displayUnit="deg"/>
    </SimpleType>
    <SimpleType name="Power">
      <Real quantity="Power" unit="W"/>
    </SimpleType>
    <SimpleType name="Temperature">
      <Real quantity="ThermodynamicTemperature" unit="K" displayUnit="degC"/>
    </SimpleType>
    <SimpleType name="Irradiance">
      <Real quantity="Irradiance" unit="W/m2"/>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Errors: invalid calls, rejected values, failed steps"/>
    <Category name="logStatusWarning" description="Warnings: values clamped or suspicious but accepted"/>
    <Category name="logCalls" description="Every FMI function call with its arguments"/>
    <Category name="logEvents" description="Model events: saturation, mode switches, internal sub-steps"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="86400.0" stepSize="60.0"/>
  <ModelVariables>
    <ScalarVariable name="configuration" valueReference="0" description="0 spherical cap (a = cap_half_angle, 3.2); 1 stepped, Aglietti et al. 2008b (a_c = 30 deg, N = 4); 2 stepped, Redi 2011 (a_c = 15 deg, N = 10); 3 stepped with central_cap_angle and step_count (3.3)" causality="parameter" variability="fixed">
      <Integer min="0" max="3" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="sphere_radius" valueReference="1" description="Aerostat (sphere) radius r (thesis 32.5 m)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.1" max="1000.0" start="32.5"/>
    </ScalarVariable>
    <ScalarVariable name="cap_half_angle" valueReference="2" description="Array half-angle a at the sphere centre, all configurations (thesis 60 deg)" causality="parameter" variability="fixed">
      <Real declaredType="Angle" unit="rad" min="1e-6" max="1.5707963267948966" start="1.0471975511965976"/>
    </ScalarVariable>
    <ScalarVariable name="central_cap_angle" valueReference="3" description="Central cap half-angle a_c of the stepped array, used only with configuration = 3 (must be &lt; cap_half_angle)" causality="parameter" variability="fixed">
      <Real declaredType="Angle" unit="rad" min="1e-6" max="1.5707963267948966" start="0.2617993877991494"/>
    </ScalarVariable>
    <ScalarVariable name="step_count" valueReference="4" description="Number N of flat annular steps, used only with configuration = 3" causality="parameter" variability="fixed">
      <Integer min="1" max="1000" start="10"/>
    </ScalarVariable>
    <ScalarVariable name="step_layout" valueReference="5" description="Stepped arrays: 0 tread outer edges on the sphere (riser depth r(cos th_i - cos th_i+1)), 1 inner edges on the sphere" causality="parameter" variability="fixed">
      <Integer min="0" max="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="cell_efficiency" valueReference="6" description="Bare solar-cell efficiency at reference_temperature (thesis 0.20)" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" max="1.0" start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="cover_transmittance" valueReference="7" description="Cover-glass transmittance (thesis 0.76; module efficiency eta0 = 0.152)" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" max="1.0" start="0.76"/>
    </ScalarVariable>
    <ScalarVariable name="temperature_coefficient" valueReference="8" description="C_t of eq 5.42: eta = eta0 (1 - C_t (T - T0)) (thesis 1e-3 /K)" causality="parameter" variability="fixed">
      <Real unit="1/K" min="0.0" max="0.1" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="reference_temperature" valueReference="9" description="T0 of eq 5.42 (thesis 298.15 K)" causality="parameter" variability="fixed">
      <Real declaredType="Temperature" unit="K" min="1.0" max="1000.0" start="298.15"/>
    </ScalarVariable>
    <ScalarVariable name="diffuse_model" valueReference="10" description="Diffuse/reflected light on curved surfaces: 0 eq A.17 as printed (thesis reproduction: cosine term only where elements face the ground), 1 exact isotropic view factors of eq 3.12 on every element (default)" causality="parameter" variability="fixed">
      <Integer min="0" max="1" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="cap_method" valueReference="11" description="Cap integral of eq A.1: 0 exact closed form, 1 Appendix A eqs A.2/A.7/A.9 (typo-corrected) with adaptive Gauss-Kronrod, rel. tol. 1e-10" causality="parameter" variability="fixed">
      <Integer min="0" max="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="perfect_tracking" valueReference="12" description="true: ignore pointing_error/ground_angle; the array axis points at the Sun, offset in elevation by pointing_error_offset: beta_s = |offset|, beta_g = pi/2 + sun_elevation + offset" causality="parameter" variability="fixed">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="pointing_error_offset" valueReference="13" description="Constant pointing error in elevation used with perfect_tracking (positive: axis above the Sun)" causality="parameter" variability="fixed">
      <Real declaredType="Angle" unit="rad" min="-3.141592653589793" max="3.141592653589793" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="direct_irradiance" valueReference="14" description="Direct-beam irradiance I_D, normal to the beam" causality="input" variability="continuous">
      <Real declaredType="Irradiance" unit="W/m2" min="0.0" max="2000.0" start="1140.614014"/>
    </ScalarVariable>
    <ScalarVariable name="diffuse_irradiance" valueReference="15" description="Diffuse sky irradiance I_S (on an upward horizontal surface)" causality="input" variability="continuous">
      <Real declaredType="Irradiance" unit="W/m2" min="0.0" max="2000.0" start="38.9983764"/>
    </ScalarVariable>
    <ScalarVariable name="reflected_irradiance" valueReference="16" description="Ground-reflected irradiance I_R (on a downward horizontal surface)" causality="input" variability="continuous">
      <Real declaredType="Irradiance" unit="W/m2" min="0.0" max="2000.0" start="163.929035"/>
    </ScalarVariable>
    <ScalarVariable name="pointing_error" valueReference="17" description="beta_s: angle between the array axis and the Sun direction (|beta_s| used, clamped at pi); ignored with perfect_tracking" causality="input" variability="continuous">
      <Real declaredType="Angle" unit="rad" min="-6.283185307179586" max="6.283185307179586" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="ground_angle" valueReference="18" description="beta_g: angle between the array axis and the downward vertical (pi/2 + axis elevation); ignored with perfect_tracking" causality="input" variability="continuous">
      <Real declaredType="Angle" unit="rad" min="-6.283185307179586" max="6.283185307179586" start="2.661089795"/>
    </ScalarVariable>
    <ScalarVariable name="sun_elevation" valueReference="19" description="Solar elevation; used only with perfect_tracking" causality="input" variability="continuous">
      <Real declaredType="Angle" unit="rad" min="-1.5707963267948966" max="1.5707963267948966" start="1.090293468"/>
    </ScalarVariable>
    <ScalarVariable name="cell_temperature" valueReference="20" description="Solar-cell temperature T of eq 5.42" causality="input" variability="continuous">
      <Real declaredType="Temperature" unit="K" min="0.0" max="1000.0" start="273.6644429"/>
    </ScalarVariable>
    <ScalarVariable name="array_area" valueReference="21" description="Solar-cell area: 2 pi r^2 (1 - cos a) for the cap (eq 3.28), 2 pi r^2 (1 - cos a_c) + pi r^2 (sin^2 a - sin^2 a_c) stepped (eq 3.29)" causality="calculatedParameter" variability="fixed">
      <Real unit="m2"/>
    </ScalarVariable>
    <ScalarVariable name="direct_power" valueReference="22" description="Electrical power from the direct beam (A.1-A.9 cap; eq 3.27 stepped)" causality="output" variability="continuous">
      <Real declaredType="Power" unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="diffuse_reflected_power" valueReference="23" description="Electrical power from diffuse sky and ground-reflected light (eqs 3.12-3.16, A.10-A.17, 3.3.2)" causality="output" variability="continuous">
      <Real declaredType="Power" unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="total_power" valueReference="24" description="direct_power + diffuse_reflected_power" causality="output" variability="continuous">
      <Real declaredType="Power" unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="lit_area" valueReference="25" description="Cell area lit by the direct beam and not shadowed by a step" causality="output" variability="continuous">
      <Real unit="m2"/>
    </ScalarVariable>
    <ScalarVariable name="efficiency" valueReference="26" description="Module efficiency eta0 (1 - C_t (T - T0)) of eq 5.42 (floored at 0)" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="energy" valueReference="27" description="Electrical energy since the start: trapezium of total_power over each communication step (0 at initialisation)" causality="output" variability="continuous">
      <Real unit="J"/>
    </ScalarVariable>
    <ScalarVariable name="applied_pointing_error" valueReference="28" description="beta_s used (input; |pointing_error_offset| with perfect tracking; axis-Sun angle with a fixed axis)" causality="output" variability="continuous">
      <Real declaredType="Angle" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="applied_ground_angle" valueReference="29" description="beta_g used (input, or pi/2 + sun_elevation + pointing_error_offset reflected into [0, pi] with perfect tracking, or pi/2 + axis_elevation with a fixed axis)" causality="output" variability="continuous">
      <Real declaredType="Angle" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="axis_mode" valueReference="30" description="Array axis: 0 from the pointing_error/ground_angle inputs (perfect tracking if perfect_tracking = true); 1 perfect tracking (as perfect_tracking = true); 2 fixed axis at axis_azimuth/axis_elevation, beta_s from sun_azimuth/sun_elevation, beta_g = pi/2 + axis_elevation" causality="parameter" variability="fixed">
      <Integer min="0" max="2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="axis_azimuth" valueReference="31" description="Azimuth of the fixed array axis, clockwise from North (axis_mode = 2; irrelevant for a vertical axis)" causality="parameter" variability="fixed">
      <Real declaredType="Angle" unit="rad" min="-6.283185307179586" max="6.283185307179586" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="axis_elevation" valueReference="32" description="Elevation of the fixed array axis above the horizontal (axis_mode = 2; pi/2: facing the zenith, the vertical array of thesis 4.2)" causality="parameter" variability="fixed">
      <Real declaredType="Angle" unit="rad" min="-1.5707963267948966" max="1.5707963267948966" start="1.5707963267948966"/>
    </ScalarVariable>
    <ScalarVariable name="sun_azimuth" valueReference="33" description="Solar azimuth, clockwise from North (Atmosphere sun_azimuth); used only with axis_mode = 2" causality="input" variability="continuous">
      <Real declaredType="Angle" unit="rad" min="-6.283185307179586" max="6.283185307179586" start="3.077315463"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="23" dependencies="15 18 20 21 34"/>
      <Unknown index="24" dependencies="16 17 19 20 21"/>
      <Unknown index="25" dependencies="15 16 17 18 19 20 21 34"/>
      <Unknown index="26" dependencies="18 20 34"/>
      <Unknown index="27" dependencies="21"/>
      <Unknown index="28" dependencies=""/>
      <Unknown index="29" dependencies="18 20 34"/>
      <Unknown index="30" dependencies="19 20"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="22" dependencies="1 2 3 4 5 6"/>
      <Unknown index="23" dependencies="15 18 20 21 34"/>
      <Unknown index="24" dependencies="16 17 19 20 21"/>
      <Unknown index="25" dependencies="15 16 17 18 19 20 21 34"/>
      <Unknown index="26" dependencies="18 20 34"/>
      <Unknown index="27" dependencies="21"/>
      <Unknown index="28" dependencies=""/>
      <Unknown index="29" dependencies="18 20 34"/>
      <Unknown index="30" dependencies="19 20"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
