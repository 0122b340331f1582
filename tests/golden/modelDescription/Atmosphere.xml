<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Atmosphere" guid="{adc1cab7-3c12-b520-2294-95ad908502c4}" description="Environment of the solar aerostat (Greenhalgh 2017 2.5, 2.6, 5.2.4.7): Sun position (NREL SPA default, PSA selectable), clear-sky spectral irradiance at altitude, air, wind, ground and sky temperatures" author="aerostat-fmi contributors" version="0.1.0" generationTool="aerostat fmi-export 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="Atmosphere" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false">
  </CoSimulation>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
      <DisplayUnit name="%" factor="100.0"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
      <DisplayUnit name="h" factor="0.0002777777777777778"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="km" factor="0.001"/>
    </Unit>
    <Unit name="kg/m3">
      <BaseUnit kg="1" m="-3"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="K">
      <BaseUnit K="1"/>
      <DisplayUnit name="degC" factor="1.0" offset="-273.15"/>
    </Unit>
    <Unit name="W/m2">
      <BaseUnit kg="1" s="-3"/>
    </Unit>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
      <DisplayUnit name="hPa" factor="0.01"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="deg">
      <BaseUnit rad="1" factor="0.017453292519943295"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Angle">
      <Real quantity="Angle" unit="rad" displayUnit="deg"/>
    </SimpleType>
    <SimpleType name="Temperature">
      <Real quantity="ThermodynamicTemperature" unit="K" displayUnit="degC"/>
    </SimpleType>
    <SimpleType name="Irradiance">
      <Real quantity="Irradiance" unit="W/m2"/>
    </SimpleType>
    <SimpleType name="Pressure">
      <Real quantity="Pressure" unit="Pa" displayUnit="hPa"/>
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
    <ScalarVariable name="latitude_deg" valueReference="0" description="Geodetic latitude of the site, degrees North" causality="parameter" variability="fixed">
      <Real unit="deg" min="-90.0" max="90.0" start="50.93"/>
    </ScalarVariable>
    <ScalarVariable name="longitude_deg" valueReference="1" description="Longitude of the site, degrees East" causality="parameter" variability="fixed">
      <Real unit="deg" min="-180.0" max="180.0" start="-1.4"/>
    </ScalarVariable>
    <ScalarVariable name="altitude" valueReference="2" description="Aerostat altitude above sea level (ISA troposphere, eq 2.65, valid to 11 km)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" max="11000.0" start="6000.0"/>
    </ScalarVariable>
    <ScalarVariable name="start_year" valueReference="3" description="UTC year of FMU time 0 (the PSA 2020 coefficients of sun_algorithm 0 and 2 are fitted for 2020-2050)" causality="parameter" variability="fixed">
      <Integer min="1950" max="2100" start="2026"/>
    </ScalarVariable>
    <ScalarVariable name="start_month" valueReference="4" description="UTC month of FMU time 0" causality="parameter" variability="fixed">
      <Integer min="1" max="12" start="6"/>
    </ScalarVariable>
    <ScalarVariable name="start_day" valueReference="5" description="UTC day of month of FMU time 0" causality="parameter" variability="fixed">
      <Integer min="1" max="31" start="21"/>
    </ScalarVariable>
    <ScalarVariable name="start_hour" valueReference="6" description="UTC hour of FMU time 0 (default noon: the operating point of the start values, physics_core::operating_point)" causality="parameter" variability="fixed">
      <Integer min="0" max="23" start="12"/>
    </ScalarVariable>
    <ScalarVariable name="start_minute" valueReference="7" description="UTC minute of FMU time 0" causality="parameter" variability="fixed">
      <Integer min="0" max="59" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="start_second" valueReference="8" description="UTC second of FMU time 0 (FMU time is seconds after this instant, UT1 = UTC)" causality="parameter" variability="fixed">
      <Real unit="s" min="0.0" max="60.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sun_algorithm" valueReference="9" description="Sun position: 0 PSA (Blanco-Muriel 2001 with 2020 coefficients, the thesis&apos; algorithm), 1 NREL SPA (Reda &amp; Andreas 2004, default), 2 PSA + apparent sidereal time + Earth-Moon barycentre term" causality="parameter" variability="fixed">
      <Integer min="0" max="2" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="delta_t" valueReference="10" description="Delta T = TT - UT1 for SPA&apos;s ephemeris time (69.2 s in 2025-2026, IERS); unused by PSA" causality="parameter" variability="fixed">
      <Real unit="s" min="-100.0" max="300.0" start="69.2"/>
    </ScalarVariable>
    <ScalarVariable name="refraction" valueReference="11" description="Add Saemundsson refraction to the reported sun_elevation and sun vector, and refract the slant path (first-order ray bending through the ISA; the Sun then stays visible ~0.9 deg longer below the 6 km horizon)" causality="parameter" variability="fixed">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="albedo" valueReference="12" description="Broadband ground albedo (4.10.1.3) for the reflected irradiance I_R" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" max="1.0" start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="solar_constant" valueReference="13" description="Mean extraterrestrial irradiance I_ave at 1 AU (2.5.2) to which the ASTM G173 spectrum is scaled" causality="parameter" variability="fixed">
      <Real declaredType="Irradiance" unit="W/m2" min="1300.0" max="1400.0" start="1367.1"/>
    </ScalarVariable>
    <ScalarVariable name="ground_altitude" valueReference="14" description="Ground altitude above sea level (bottom of the atmospheric column)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" max="5000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="precipitable_water" valueReference="15" description="Precipitable water above the ground (0.014164 m = 1.4164 cm, U.S. Standard Atmosphere); scale height 2 km" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" max="0.1" start="0.014164000000000001"/>
    </ScalarVariable>
    <ScalarVariable name="ozone_column" valueReference="16" description="Total ozone column at STP (0.003438 m = 0.3438 atm-cm), all above the aerostat" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" max="0.01" start="0.003438"/>
    </ScalarVariable>
    <ScalarVariable name="aerosol_type" valueReference="17" description="Aerosol model of Table 2.5 for the Angstrom exponents: 0 rural, 1 urban, 2 maritime, 3 tropospheric" causality="parameter" variability="fixed">
      <Integer min="0" max="3" start="3"/>
    </ScalarVariable>
    <ScalarVariable name="air_model" valueReference="18" description="Air temperature/pressure: 0 ISA (eqs 2.65-2.66), 1 seasonal site model (2.6.2, eq 2.68; default), 2 fixed values" causality="parameter" variability="fixed">
      <Integer min="0" max="2" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="seasonal_statistic" valueReference="19" description="Seasonal site model statistic: -1 daily minimum, 0 mean, 1 daily maximum" causality="parameter" variability="fixed">
      <Integer min="-1" max="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="fixed_air_temperature" valueReference="20" description="Air temperature for air_model = 2 (default 267.5 K, Table 5.4)" causality="parameter" variability="fixed">
      <Real declaredType="Temperature" unit="K" min="150.0" max="350.0" start="267.5"/>
    </ScalarVariable>
    <ScalarVariable name="fixed_air_pressure" valueReference="21" description="Air pressure for air_model = 2 (default ISA at 6 km)" causality="parameter" variability="fixed">
      <Real declaredType="Pressure" unit="Pa" min="1000.0" max="110000.0" start="47181.01851710773"/>
    </ScalarVariable>
    <ScalarVariable name="site_relative_humidity" valueReference="22" description="Relative humidity at the aerostat as a FRACTION (default 0.4077 = 40.77 %, 2.6.2); also selects the Table 2.5 Angstrom exponents" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" max="1.0" start="0.4077"/>
    </ScalarVariable>
    <ScalarVariable name="wind_model" valueReference="23" description="Wind speed: 0 mean profile speed at the altitude (2.6.3), 1 fixed_wind_speed, 2 Weibull samples (seed wind_seed)" causality="parameter" variability="fixed">
      <Integer min="0" max="2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="fixed_wind_speed" valueReference="24" description="Wind speed for wind_model = 1" causality="parameter" variability="fixed">
      <Real unit="m/s" min="0.0" max="150.0" start="20.1"/>
    </ScalarVariable>
    <ScalarVariable name="wind_seed" valueReference="25" description="Seed of the Weibull wind samples (wind_model = 2)" causality="parameter" variability="fixed">
      <Integer min="0" max="2147483647" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="wind_sample_interval" valueReference="26" description="Interval between Weibull samples, linearly interpolated (wind_model = 2)" causality="parameter" variability="fixed">
      <Real unit="s" min="0.001" max="1000000.0" start="60.0"/>
    </ScalarVariable>
    <ScalarVariable name="wind_from_direction_deg" valueReference="27" description="Direction the wind blows FROM, degrees clockwise from North (default 0: the midsummer day&apos;s northerly, physics_core::operating_point)" causality="parameter" variability="fixed">
      <Real unit="deg" min="-360.0" max="360.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="gust_amplitude" valueReference="28" description="Peak speed of a discrete 1-cos gust added to the wind speed (0 = no gust; 10.5 m/s in 4.5.2)" causality="parameter" variability="fixed">
      <Real unit="m/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="gust_onset" valueReference="29" description="FMU time at which the gust starts" causality="parameter" variability="fixed">
      <Real unit="s" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="gust_duration" valueReference="30" description="Duration of the 1-cos gust (not given by the thesis)" causality="parameter" variability="fixed">
      <Real unit="s" min="0.001" max="1000000.0" start="120.0"/>
    </ScalarVariable>
    <ScalarVariable name="ground_model" valueReference="31" description="Ground temperature: 0 seasonal + diurnal cosines fitted to the extremes, 1 constant ground_temperature_fixed" causality="parameter" variability="fixed">
      <Integer min="0" max="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="ground_temperature_max" valueReference="32" description="Annual maximum ground temperature (Tables 5.4-5.5: 309.82 K)" causality="parameter" variability="fixed">
      <Real declaredType="Temperature" unit="K" min="200.0" max="350.0" start="309.82"/>
    </ScalarVariable>
    <ScalarVariable name="ground_temperature_min" valueReference="33" description="Annual minimum ground temperature (Table 5.5: 272.59 K)" causality="parameter" variability="fixed">
      <Real declaredType="Temperature" unit="K" min="200.0" max="350.0" start="272.59"/>
    </ScalarVariable>
    <ScalarVariable name="ground_diurnal_amplitude_summer" valueReference="34" description="Diurnal amplitude of the ground temperature at the seasonal peak" causality="parameter" variability="fixed">
      <Real unit="K" min="0.0" max="50.0" start="14.0"/>
    </ScalarVariable>
    <ScalarVariable name="ground_diurnal_amplitude_winter" valueReference="35" description="Diurnal amplitude of the ground temperature at the seasonal minimum" causality="parameter" variability="fixed">
      <Real unit="K" min="0.0" max="50.0" start="3.0"/>
    </ScalarVariable>
    <ScalarVariable name="ground_peak_day" valueReference="36" description="Day of year of the seasonal ground temperature maximum" causality="parameter" variability="fixed">
      <Real unit="1" min="1.0" max="366.0" start="196.0"/>
    </ScalarVariable>
    <ScalarVariable name="ground_peak_solar_hour" valueReference="37" description="Local solar hour of the daily ground temperature maximum" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" max="24.0" start="14.0"/>
    </ScalarVariable>
    <ScalarVariable name="ground_temperature_fixed" valueReference="38" description="Ground temperature for ground_model = 1" causality="parameter" variability="fixed">
      <Real declaredType="Temperature" unit="K" min="200.0" max="350.0" start="285.705"/>
    </ScalarVariable>
    <ScalarVariable name="ground_emissivity" valueReference="39" description="Ground infrared emissivity (eq 5.20)" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" max="1.0" start="0.95"/>
    </ScalarVariable>
    <ScalarVariable name="clamp_ir_transmittance" valueReference="40" description="Clamp the IR transmittance of eq 5.21 to [0, 1] (false: thesis-faithful, exceeds 1 above ~0.4 p0)" causality="parameter" variability="fixed">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="gust_speed" valueReference="41" description="External gust speed added to the wind speed along the wind direction" causality="input" variability="continuous">
      <Real unit="m/s" min="-200.0" max="200.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sun_azimuth" valueReference="42" description="Solar azimuth alpha_s, clockwise from North (0..2 pi)" causality="output" variability="continuous">
      <Real declaredType="Angle" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="sun_elevation" valueReference="43" description="Solar elevation epsilon_s, topocentric, true (apparent if refraction)" causality="output" variability="continuous">
      <Real declaredType="Angle" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="sun_vector_x" valueReference="44" description="Sun unit vector, North component (global axes x North, y West, z up; eqs 4.1-4.2)" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="sun_vector_y" valueReference="45" description="Sun unit vector, West component" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="sun_vector_z" valueReference="46" description="Sun unit vector, up component" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="direct_normal_irradiance" valueReference="47" description="Clear-sky direct normal irradiance I_D at the aerostat (2.5.3)" causality="output" variability="continuous">
      <Real declaredType="Irradiance" unit="W/m2"/>
    </ScalarVariable>
    <ScalarVariable name="diffuse_irradiance" valueReference="48" description="Diffuse sky irradiance I_S on an upward horizontal surface (2.5.4)" causality="output" variability="continuous">
      <Real declaredType="Irradiance" unit="W/m2"/>
    </ScalarVariable>
    <ScalarVariable name="reflected_irradiance" valueReference="49" description="Ground-reflected irradiance I_R on a downward horizontal surface at the aerostat" causality="output" variability="continuous">
      <Real declaredType="Irradiance" unit="W/m2"/>
    </ScalarVariable>
    <ScalarVariable name="extraterrestrial_irradiance" valueReference="50" description="Extraterrestrial irradiance I_0 (eq 2.35)" causality="output" variability="continuous">
      <Real declaredType="Irradiance" unit="W/m2"/>
    </ScalarVariable>
    <ScalarVariable name="air_temperature" valueReference="51" description="Air temperature at the aerostat" causality="output" variability="continuous">
      <Real declaredType="Temperature" unit="K"/>
    </ScalarVariable>
    <ScalarVariable name="air_pressure" valueReference="52" description="Air pressure at the aerostat" causality="output" variability="continuous">
      <Real declaredType="Pressure" unit="Pa"/>
    </ScalarVariable>
    <ScalarVariable name="air_density" valueReference="53" description="Dry-air density p/(R T), eq 2.67" causality="output" variability="continuous">
      <Real unit="kg/m3"/>
    </ScalarVariable>
    <ScalarVariable name="relative_humidity" valueReference="54" description="Relative humidity at the aerostat, fraction 0-1" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="wind_speed" valueReference="55" description="Horizontal wind speed (model speed + parameter gust + gust_speed input)" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="wind_direction" valueReference="56" description="Direction the wind blows FROM, clockwise from North" causality="output" variability="continuous">
      <Real declaredType="Angle" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="dynamic_pressure" valueReference="57" description="Dynamic pressure rho u^2 / 2 of the wind" causality="output" variability="continuous">
      <Real declaredType="Pressure" unit="Pa"/>
    </ScalarVariable>
    <ScalarVariable name="ground_temperature" valueReference="58" description="Ground surface temperature (2.6.4 stand-in)" causality="output" variability="continuous">
      <Real declaredType="Temperature" unit="K"/>
    </ScalarVariable>
    <ScalarVariable name="ground_ir_flux" valueReference="59" description="Ground infrared flux at the aerostat q_IR,g (eqs 5.20-5.21)" causality="output" variability="continuous">
      <Real declaredType="Irradiance" unit="W/m2"/>
    </ScalarVariable>
    <ScalarVariable name="sky_temperature" valueReference="60" description="Effective sky temperature T_sky (eq 5.25)" causality="output" variability="continuous">
      <Real declaredType="Temperature" unit="K"/>
    </ScalarVariable>
    <ScalarVariable name="airmass_model" valueReference="61" description="0 thesis eq 2.42 sea-level airmass fits (Sun set at true elevation 0); 1 slant path of a spherical atmosphere from the aerostat altitude (default: beam down to the horizon dip, scaled by the visible solar-disc fraction)" causality="parameter" variability="fixed">
      <Integer min="0" max="1" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="multiple_reflection" valueReference="62" description="Add the ground-sky multiple reflection (SPECTRL2 Ig, with albedo) to the diffuse irradiance I_S" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="sun_visible_fraction" valueReference="63" description="Fraction of the solar disc above the aerostat&apos;s horizon (factor on the direct irradiance)" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="horizon_dip" valueReference="64" description="Depression of the horizon below the horizontal at the aerostat (0 with airmass_model = 0)" causality="output" variability="continuous">
      <Real declaredType="Angle" unit="rad"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="43" dependencies=""/>
      <Unknown index="44" dependencies=""/>
      <Unknown index="45" dependencies=""/>
      <Unknown index="46" dependencies=""/>
      <Unknown index="47" dependencies=""/>
      <Unknown index="48" dependencies=""/>
      <Unknown index="49" dependencies=""/>
      <Unknown index="50" dependencies=""/>
      <Unknown index="51" dependencies=""/>
      <Unknown index="52" dependencies=""/>
      <Unknown index="53" dependencies=""/>
      <Unknown index="54" dependencies=""/>
      <Unknown index="55" dependencies=""/>
      <Unknown index="56" dependencies="42"/>
      <Unknown index="57" dependencies=""/>
      <Unknown index="58" dependencies="42"/>
      <Unknown index="59" dependencies=""/>
      <Unknown index="60" dependencies=""/>
      <Unknown index="61" dependencies=""/>
      <Unknown index="64" dependencies=""/>
      <Unknown index="65" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="43" dependencies=""/>
      <Unknown index="44" dependencies=""/>
      <Unknown index="45" dependencies=""/>
      <Unknown index="46" dependencies=""/>
      <Unknown index="47" dependencies=""/>
      <Unknown index="48" dependencies=""/>
      <Unknown index="49" dependencies=""/>
      <Unknown index="50" dependencies=""/>
      <Unknown index="51" dependencies=""/>
      <Unknown index="52" dependencies=""/>
      <Unknown index="53" dependencies=""/>
      <Unknown index="54" dependencies=""/>
      <Unknown index="55" dependencies=""/>
      <Unknown index="56" dependencies="42"/>
      <Unknown index="57" dependencies=""/>
      <Unknown index="58" dependencies="42"/>
      <Unknown index="59" dependencies=""/>
      <Unknown index="60" dependencies=""/>
      <Unknown index="61" dependencies=""/>
      <Unknown index="64" dependencies=""/>
      <Unknown index="65" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
