<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="ElevationDrive" guid="{e669e893-43e9-5b46-5dee-377bb71f0d9d}" description="Elevation drive of the solar aerostat: two geared DC motors, eq 4.43 of Greenhalgh (2017), exact ZOH integration" author="aerostat-fmi contributors" version="0.1.0" generationTool="aerostat fmi-export 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="ElevationDrive" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false">
  </CoSimulation>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
      <DisplayUnit name="%" factor="100.0"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="A">
      <BaseUnit A="1"/>
    </Unit>
    <Unit name="V">
      <BaseUnit kg="1" m="2" s="-3" A="-1"/>
    </Unit>
    <Unit name="Ohm">
      <BaseUnit kg="1" m="2" s="-3" A="-2"/>
    </Unit>
    <Unit name="H">
      <BaseUnit kg="1" m="2" s="-2" A="-2"/>
    </Unit>
    <Unit name="W">
      <BaseUnit kg="1" m="2" s="-3"/>
      <DisplayUnit name="kW" factor="0.001"/>
    </Unit>
    <Unit name="J">
      <BaseUnit kg="1" m="2" s="-2"/>
      <DisplayUnit name="kWh" factor="2.7777777777777776e-7"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N.m/A">
      <BaseUnit kg="1" m="2" s="-2" A="-1"/>
    </Unit>
    <Unit name="V.s/rad">
      <BaseUnit kg="1" m="2" s="-2" A="-1" rad="-1"/>
    </Unit>
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1"/>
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
    <SimpleType name="Current">
      <Real quantity="ElectricCurrent" unit="A"/>
    </SimpleType>
    <SimpleType name="Power">
      <Real quantity="Power" unit="W"/>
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
  <DefaultExperiment startTime="0.0" stopTime="120.0" stepSize="0.01"/>
  <ModelVariables>
    <ScalarVariable name="gear_ratio" valueReference="0" description="Gear ratio K_G motor:load (4.7.1)" causality="parameter" variability="fixed">
      <Real unit="1" min="1.0" max="100000.0" start="1686.0"/>
    </ScalarVariable>
    <ScalarVariable name="motor_count" valueReference="1" description="Number of motors on the elevation axis (eq 4.37)" causality="parameter" variability="fixed">
      <Real unit="1" min="1.0" max="8.0" start="2.0"/>
    </ScalarVariable>
    <ScalarVariable name="load_inertia" valueReference="2" description="Aerostat inertia about the elevation axis J_2 (eq 4.29)" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="1.0" max="10000000000.0" start="32100000.0"/>
    </ScalarVariable>
    <ScalarVariable name="load_damping" valueReference="3" description="Viscous friction of the load b_2 (not given by the thesis)" causality="parameter" variability="fixed">
      <Real unit="N.m.s/rad" min="0.0" max="10000000000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="supply_voltage" valueReference="4" description="Supply limit: applied voltage is clipped to +-this (4.7.3)" causality="parameter" variability="fixed">
      <Real declaredType="Voltage" unit="V" min="1.0" max="1000.0" start="48.0"/>
    </ScalarVariable>
    <ScalarVariable name="motor_resistance" valueReference="5" description="Armature resistance R (Table 4.4)" causality="parameter" variability="fixed">
      <Real unit="Ohm" min="1e-6" max="1000.0" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="motor_inductance" valueReference="6" description="Armature inductance L (Table 4.4)" causality="parameter" variability="fixed">
      <Real unit="H" min="1e-9" max="10.0" start="0.00069"/>
    </ScalarVariable>
    <ScalarVariable name="motor_torque_constant" valueReference="7" description="Motor torque constant K_m (Table 4.4)" causality="parameter" variability="fixed">
      <Real unit="N.m/A" min="1e-6" max="1000.0" start="1.268"/>
    </ScalarVariable>
    <ScalarVariable name="motor_emf_constant" valueReference="8" description="Back-emf constant K_e (equal to K_m in SI, eq 4.33)" causality="parameter" variability="fixed">
      <Real unit="V.s/rad" min="1e-6" max="1000.0" start="1.268"/>
    </ScalarVariable>
    <ScalarVariable name="motor_inertia" valueReference="9" description="Rotor inertia J_1 (Table 4.4)" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="0.0" max="1000.0" start="0.018"/>
    </ScalarVariable>
    <ScalarVariable name="motor_damping" valueReference="10" description="Rotor viscous friction b_1 (Table 4.4, calculated value)" causality="parameter" variability="fixed">
      <Real unit="N.m.s/rad" min="0.0" max="1000.0" start="0.156"/>
    </ScalarVariable>
    <ScalarVariable name="initial_angle" valueReference="11" description="Elevation angle at the start time (default: the array on the Sun at the operating point, physics_core::operating_point)" causality="parameter" variability="fixed">
      <Real declaredType="Angle" unit="rad" min="-10.0" max="10.0" start="1.331162267"/>
    </ScalarVariable>
    <ScalarVariable name="initial_rate" valueReference="12" description="Elevation rate at the start time" causality="parameter" variability="fixed">
      <Real declaredType="AngularVelocity" unit="rad/s" min="-1.0" max="1.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="voltage" valueReference="13" description="Commanded motor voltage (clipped to the supply)" causality="input" variability="continuous">
      <Real declaredType="Voltage" unit="V" min="-10000.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="disturbance_torque" valueReference="14" description="External torque on the load, positive in +angle direction (eq 4.43; Table 4.3)" causality="input" variability="continuous">
      <Real declaredType="Torque" unit="N.m" min="-10000000.0" max="10000000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="angle" valueReference="15" description="Elevation angle of the aerostat theta_2" causality="output" variability="continuous">
      <Real declaredType="Angle" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="rate" valueReference="16" description="Elevation rate omega_2" causality="output" variability="continuous">
      <Real declaredType="AngularVelocity" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="current" valueReference="17" description="Armature current of each motor" causality="output" variability="continuous">
      <Real declaredType="Current" unit="A"/>
    </ScalarVariable>
    <ScalarVariable name="motor_speed" valueReference="18" description="Motor shaft speed omega_1 = K_G omega_2 (eq 4.41)" causality="output" variability="continuous">
      <Real declaredType="AngularVelocity" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="motor_torque" valueReference="19" description="Torque of each motor K_m i (eq 4.34)" causality="output" variability="continuous">
      <Real declaredType="Torque" unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="applied_voltage" valueReference="20" description="Voltage applied after the supply limit" causality="output" variability="continuous">
      <Real declaredType="Voltage" unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="electrical_power" valueReference="21" description="Electrical power drawn by all motors n v i" causality="output" variability="continuous">
      <Real declaredType="Power" unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="electrical_energy" valueReference="22" description="Electrical energy drawn since the start time (exact for ZOH inputs to first order in the step)" causality="output" variability="continuous">
      <Real unit="J"/>
    </ScalarVariable>
    <ScalarVariable name="lost_motors" valueReference="23" description="Number of motors lost (disconnected: no torque, no current) from the next step; 0 = none" causality="input" variability="discrete">
      <Integer min="0" max="8" start="0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="16" dependencies=""/>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies=""/>
      <Unknown index="19" dependencies=""/>
      <Unknown index="20" dependencies=""/>
      <Unknown index="21" dependencies="14"/>
      <Unknown index="22" dependencies="14"/>
      <Unknown index="23" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="16" dependencies=""/>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies=""/>
      <Unknown index="19" dependencies=""/>
      <Unknown index="20" dependencies=""/>
      <Unknown index="21" dependencies="14"/>
      <Unknown index="22" dependencies="14"/>
      <Unknown index="23" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
