<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Thermal" guid="{cca96575-08c8-58b8-f3e1-10943a01cd4b}" description="Thermal model of the ballonet solar aerostat (Greenhalgh 2017 ch 5): meshed envelope, three-layer array, ballonet membrane, helium and ballonet air, valve" author="aerostat-fmi contributors" version="0.1.0" generationTool="aerostat fmi-export 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="Thermal" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false">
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
    <Unit name="m2">
      <BaseUnit m="2"/>
    </Unit>
    <Unit name="m3">
      <BaseUnit m="3"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="kg/s">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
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
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
      <DisplayUnit name="kN" factor="0.001"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
      <DisplayUnit name="kN/m" factor="0.001"/>
    </Unit>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
      <DisplayUnit name="hPa" factor="0.01"/>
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
  <DefaultExperiment startTime="0.0" stopTime="3600.0" stepSize="60.0"/>
  <ModelVariables>
    <ScalarVariable name="helium_mass" valueReference="0" description="Helium mass m_He (5.4: 13 368 kg initial estimate; default 11 386.5 kg, the operating point&apos;s trim, physics_core::operating_point)" causality="parameter" variability="fixed">
      <Real unit="kg" min="1.0" max="1000000.0" start="11386.5"/>
    </ScalarVariable>
    <ScalarVariable name="required_superpressure" valueReference="1" description="Required super-pressure: the valve regulates the ballonet against p_air + this (5.2.5.3)" causality="parameter" variability="fixed">
      <Real declaredType="Pressure" unit="Pa" min="0.0" max="100000.0" start="1430.0"/>
    </ScalarVariable>
    <ScalarVariable name="valve_area" valueReference="2" description="Ballonet valve area A_v (0.032 m2, 5.6)" causality="parameter" variability="fixed">
      <Real unit="m2" min="0.0" max="10.0" start="0.032"/>
    </ScalarVariable>
    <ScalarVariable name="valve_discharge_coefficient" valueReference="3" description="Valve discharge coefficient C_v (eq 5.45; not given in the thesis)" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" max="2.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="n_elements" valueReference="4" description="Target number of envelope triangles (latitude-longitude mesh; the actual count is envelope_elements). At most 19200: the initialisation must fit its work bound of 5 s of CPU" causality="parameter" variability="fixed">
      <Integer min="20" max="19200" start="1000"/>
    </ScalarVariable>
    <ScalarVariable name="max_substep" valueReference="5" description="Largest internal implicit-Euler step" causality="parameter" variability="fixed">
      <Real unit="s" min="0.01" max="3600.0" start="30.0"/>
    </ScalarVariable>
    <ScalarVariable name="membrane_volume" valueReference="6" description="Ballonet volume used to place the flat membrane; 0 = the initial equilibrium volume" causality="parameter" variability="fixed">
      <Real unit="m3" min="0.0" max="200000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="radius" valueReference="7" description="Envelope radius" causality="parameter" variability="fixed">
      <Real unit="m" min="1.0" max="100.0" start="32.5"/>
    </ScalarVariable>
    <ScalarVariable name="cap_half_angle" valueReference="8" description="Half-angle a of the solar-array cap about +z_body (60 deg)" causality="parameter" variability="fixed">
      <Real declaredType="Angle" unit="rad" min="0.0" max="3.1416" start="1.0471975511965976"/>
    </ScalarVariable>
    <ScalarVariable name="perfect_tracking" valueReference="9" description="Perfect Sun tracking: Sun along +z_body, ground direction from the sun_elevation input (vector inputs ignored)" causality="parameter" variability="fixed">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="min_tracking_elevation" valueReference="10" description="With perfect_tracking: the array axis never points below this elevation (at night)" causality="parameter" variability="fixed">
      <Real declaredType="Angle" unit="rad" min="-1.6" max="1.6" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="clamp_ir_transmittance" valueReference="11" description="Clamp eq 5.21 to [0, 1] (as printed it exceeds 1 at 6 km)" causality="parameter" variability="fixed">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="diffuse_clipping" valueReference="12" description="Apply the &apos;cos(phi) = 0 outside +-90 deg&apos; sentence of 5.2.4.6 to eqs 5.14-5.15" causality="parameter" variability="fixed">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="alpha_envelope" valueReference="13" description="Envelope external solar absorptivity (Table 5.2: 0.39)" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" max="1.0" start="0.39"/>
    </ScalarVariable>
    <ScalarVariable name="eps_envelope_external" valueReference="14" description="Envelope external emissivity (0.87)" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" max="1.0" start="0.87"/>
    </ScalarVariable>
    <ScalarVariable name="eps_envelope_internal" valueReference="15" description="Envelope (and membrane) internal emissivity (0.90)" causality="parameter" variability="fixed">
      <Real unit="1" min="0.01" max="0.999" start="0.9"/>
    </ScalarVariable>
    <ScalarVariable name="envelope_thickness" valueReference="16" description="Envelope thickness (0.406 mm)" causality="parameter" variability="fixed">
      <Real unit="m" min="1e-6" max="0.01" start="0.000406"/>
    </ScalarVariable>
    <ScalarVariable name="alpha_glass" valueReference="17" description="Cover-glass absorptivity (Table 5.1: 0.24)" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" max="1.0" start="0.24"/>
    </ScalarVariable>
    <ScalarVariable name="eps_glass" valueReference="18" description="Cover-glass emissivity (0.86)" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" max="1.0" start="0.86"/>
    </ScalarVariable>
    <ScalarVariable name="alpha_cells" valueReference="19" description="Solar-cell absorptivity (0.64)" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" max="1.0" start="0.64"/>
    </ScalarVariable>
    <ScalarVariable name="cell_efficiency" valueReference="20" description="Cell efficiency eta_0 at 298.15 K (eq 5.42: 0.2)" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" max="1.0" start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="cell_temperature_coefficient" valueReference="21" description="Efficiency-temperature coefficient C_t (1e-3 1/K)" causality="parameter" variability="fixed">
      <Real unit="1/K" min="0.0" max="0.1" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="material_strength" valueReference="22" description="Envelope mechanical resistance s d (15.88 kN/50 mm = 317 600 N/m)" causality="parameter" variability="fixed">
      <Real unit="N/m" min="1.0" max="10000000.0" start="317600.0"/>
    </ScalarVariable>
    <ScalarVariable name="safety_factor" valueReference="23" description="Envelope factor of safety f_s (4)" causality="parameter" variability="fixed">
      <Real unit="1" min="1.0" max="20.0" start="4.0"/>
    </ScalarVariable>
    <ScalarVariable name="direct_normal_irradiance" valueReference="24" description="Direct normal irradiance I_D" causality="input" variability="continuous">
      <Real declaredType="Irradiance" unit="W/m2" min="0.0" max="2000.0" start="1140.614014"/>
    </ScalarVariable>
    <ScalarVariable name="diffuse_irradiance" valueReference="25" description="Diffuse irradiance I_S" causality="input" variability="continuous">
      <Real declaredType="Irradiance" unit="W/m2" min="0.0" max="2000.0" start="38.9983764"/>
    </ScalarVariable>
    <ScalarVariable name="reflected_irradiance" valueReference="26" description="Ground-reflected irradiance I_R" causality="input" variability="continuous">
      <Real declaredType="Irradiance" unit="W/m2" min="0.0" max="2000.0" start="163.929035"/>
    </ScalarVariable>
    <ScalarVariable name="sun_body_x" valueReference="27" description="Unit vector to the Sun, body frame x" causality="input" variability="continuous">
      <Real unit="1" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sun_body_y" valueReference="28" description="Unit vector to the Sun, body frame y" causality="input" variability="continuous">
      <Real unit="1" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="sun_body_z" valueReference="29" description="Unit vector to the Sun, body frame z (array axis)" causality="input" variability="continuous">
      <Real unit="1" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="ground_body_x" valueReference="30" description="Unit vector to the ground (nadir), body frame x" causality="input" variability="continuous">
      <Real unit="1" start="0.4612533454"/>
    </ScalarVariable>
    <ScalarVariable name="ground_body_y" valueReference="31" description="Unit vector to the ground (nadir), body frame y" causality="input" variability="continuous">
      <Real unit="1" start="-0.0299573161"/>
    </ScalarVariable>
    <ScalarVariable name="ground_body_z" valueReference="32" description="Unit vector to the ground (nadir), body frame z" causality="input" variability="continuous">
      <Real unit="1" start="-0.886762601"/>
    </ScalarVariable>
    <ScalarVariable name="sun_elevation" valueReference="33" description="Sun elevation (used with perfect_tracking)" causality="input" variability="continuous">
      <Real declaredType="Angle" unit="rad" start="1.090293468"/>
    </ScalarVariable>
    <ScalarVariable name="air_temperature" valueReference="34" description="Ambient air temperature" causality="input" variability="continuous">
      <Real declaredType="Temperature" unit="K" min="0.0" max="400.0" start="254.9022384"/>
    </ScalarVariable>
    <ScalarVariable name="air_pressure" valueReference="35" description="Ambient air pressure" causality="input" variability="continuous">
      <Real declaredType="Pressure" unit="Pa" min="0.0" max="200000.0" start="48026.547998"/>
    </ScalarVariable>
    <ScalarVariable name="relative_humidity" valueReference="36" description="Relative humidity (fraction) for the sky temperature, eqs 5.25-5.26" causality="input" variability="continuous">
      <Real unit="1" min="0.0" max="1.0" start="0.4077"/>
    </ScalarVariable>
    <ScalarVariable name="wind_speed" valueReference="37" description="Wind speed relative to the aerostat (external convection, eq 5.37)" causality="input" variability="continuous">
      <Real unit="m/s" min="0.0" max="200.0" start="20.1"/>
    </ScalarVariable>
    <ScalarVariable name="ground_temperature" valueReference="38" description="Ground temperature (eq 5.20)" causality="input" variability="continuous">
      <Real declaredType="Temperature" unit="K" min="0.0" max="400.0" start="306.5759878"/>
    </ScalarVariable>
    <ScalarVariable name="gas_temperature" valueReference="39" description="Helium temperature" causality="output" variability="continuous">
      <Real declaredType="Temperature" unit="K"/>
    </ScalarVariable>
    <ScalarVariable name="ballonet_temperature" valueReference="40" description="Ballonet air temperature" causality="output" variability="continuous">
      <Real declaredType="Temperature" unit="K"/>
    </ScalarVariable>
    <ScalarVariable name="gas_pressure" valueReference="41" description="Gas pressure (helium and ballonet air)" causality="output" variability="continuous">
      <Real declaredType="Pressure" unit="Pa"/>
    </ScalarVariable>
    <ScalarVariable name="superpressure" valueReference="42" description="Gas pressure minus ambient pressure" causality="output" variability="continuous">
      <Real declaredType="Pressure" unit="Pa"/>
    </ScalarVariable>
    <ScalarVariable name="ballonet_volume" valueReference="43" description="Ballonet air volume" causality="output" variability="continuous">
      <Real unit="m3"/>
    </ScalarVariable>
    <ScalarVariable name="ballonet_air_mass" valueReference="44" description="Ballonet air mass" causality="output" variability="continuous">
      <Real unit="kg"/>
    </ScalarVariable>
    <ScalarVariable name="valve_mass_flow" valueReference="45" description="Valve mass flow into the ballonet (eq 5.45)" causality="output" variability="continuous">
      <Real unit="kg/s"/>
    </ScalarVariable>
    <ScalarVariable name="net_buoyancy" valueReference="46" description="Net buoyancy, eq 5.69" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="envelope_temperature_min" valueReference="47" description="Lowest envelope element temperature" causality="output" variability="continuous">
      <Real declaredType="Temperature" unit="K"/>
    </ScalarVariable>
    <ScalarVariable name="envelope_temperature_mean" valueReference="48" description="Area-weighted mean envelope temperature" causality="output" variability="continuous">
      <Real declaredType="Temperature" unit="K"/>
    </ScalarVariable>
    <ScalarVariable name="envelope_temperature_max" valueReference="49" description="Highest envelope element temperature" causality="output" variability="continuous">
      <Real declaredType="Temperature" unit="K"/>
    </ScalarVariable>
    <ScalarVariable name="cell_temperature_min" valueReference="50" description="Lowest solar-cell element temperature" causality="output" variability="continuous">
      <Real declaredType="Temperature" unit="K"/>
    </ScalarVariable>
    <ScalarVariable name="cell_temperature_mean" valueReference="51" description="Area-weighted mean solar-cell temperature" causality="output" variability="continuous">
      <Real declaredType="Temperature" unit="K"/>
    </ScalarVariable>
    <ScalarVariable name="cell_temperature_max" valueReference="52" description="Highest solar-cell element temperature" causality="output" variability="continuous">
      <Real declaredType="Temperature" unit="K"/>
    </ScalarVariable>
    <ScalarVariable name="electrical_power" valueReference="53" description="Electrical power drawn from the cells, eq 5.42" causality="output" variability="continuous">
      <Real declaredType="Power" unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="stress_resultant" valueReference="54" description="Envelope stress resultant s d = r dp / 2 (eq 2.8)" causality="output" variability="continuous">
      <Real unit="N/m"/>
    </ScalarVariable>
    <ScalarVariable name="stress_margin" valueReference="55" description="material_strength / safety_factor - stress_resultant (eq 2.9 satisfied when positive)" causality="output" variability="continuous">
      <Real unit="N/m"/>
    </ScalarVariable>
    <ScalarVariable name="energy_residual" valueReference="56" description="Energy balance residual since initialisation: dU - (absorbed - emitted - convected - electrical + valve enthalpy)" causality="output" variability="continuous">
      <Real unit="J"/>
    </ScalarVariable>
    <ScalarVariable name="energy_residual_relative" valueReference="57" description="energy_residual over the gross boundary energy" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="absorbed_energy" valueReference="58" description="Absorbed solar + IR energy since initialisation" causality="output" variability="continuous">
      <Real unit="J"/>
    </ScalarVariable>
    <ScalarVariable name="allowable_superpressure" valueReference="59" description="Allowable super-pressure, eq 5.66 (4886 Pa)" causality="calculatedParameter" variability="fixed">
      <Real declaredType="Pressure" unit="Pa"/>
    </ScalarVariable>
    <ScalarVariable name="envelope_elements" valueReference="60" description="Envelope elements in the mesh" causality="calculatedParameter" variability="fixed">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="membrane_elements" valueReference="61" description="Membrane elements in the mesh" causality="calculatedParameter" variability="fixed">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="view_factor_defect" valueReference="62" description="Largest raw row-sum defect of the view factors before the diagonal correction" causality="calculatedParameter" variability="fixed">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="reset_solver_each_step" valueReference="63" description="No effect (kept so that the systems that set it still load): the Newton workspace is kept across steps, and a run restored from a saved FMU state reproduces the original bit for bit without it (the state records where the kept Jacobian was linearised)" causality="parameter" variability="fixed">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="valve_fault" valueReference="64" description="Ballonet valve: 0 regulating (eq 5.45 against p_air + required_superpressure), 1 stuck closed (no flow), 2 stuck open (eq 5.45 against p_air)" causality="input" variability="discrete">
      <Integer min="0" max="2" start="0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="40" dependencies=""/>
      <Unknown index="41" dependencies=""/>
      <Unknown index="42" dependencies=""/>
      <Unknown index="43" dependencies="36"/>
      <Unknown index="44" dependencies=""/>
      <Unknown index="45" dependencies=""/>
      <Unknown index="46" dependencies="35 36"/>
      <Unknown index="47" dependencies="35 36"/>
      <Unknown index="48" dependencies=""/>
      <Unknown index="49" dependencies=""/>
      <Unknown index="50" dependencies=""/>
      <Unknown index="51" dependencies=""/>
      <Unknown index="52" dependencies=""/>
      <Unknown index="53" dependencies=""/>
      <Unknown index="54" dependencies="25 26 27 28 29 30 31 32 33 34 35 36 37 38 39"/>
      <Unknown index="55" dependencies="36"/>
      <Unknown index="56" dependencies="36"/>
      <Unknown index="57" dependencies=""/>
      <Unknown index="58" dependencies=""/>
      <Unknown index="59" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="40" dependencies=""/>
      <Unknown index="41" dependencies=""/>
      <Unknown index="42" dependencies=""/>
      <Unknown index="43" dependencies="36"/>
      <Unknown index="44" dependencies=""/>
      <Unknown index="45" dependencies=""/>
      <Unknown index="46" dependencies="35 36"/>
      <Unknown index="47" dependencies="35 36"/>
      <Unknown index="48" dependencies=""/>
      <Unknown index="49" dependencies=""/>
      <Unknown index="50" dependencies=""/>
      <Unknown index="51" dependencies=""/>
      <Unknown index="52" dependencies=""/>
      <Unknown index="53" dependencies=""/>
      <Unknown index="54" dependencies="25 26 27 28 29 30 31 32 33 34 35 36 37 38 39"/>
      <Unknown index="55" dependencies="36"/>
      <Unknown index="56" dependencies="36"/>
      <Unknown index="57" dependencies=""/>
      <Unknown index="58" dependencies=""/>
      <Unknown index="59" dependencies=""/>
      <Unknown index="60"/>
      <Unknown index="61"/>
      <Unknown index="62"/>
      <Unknown index="63"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
