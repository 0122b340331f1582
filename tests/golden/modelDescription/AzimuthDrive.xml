<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="AzimuthDrive" guid="{d07b3348-39c7-101e-6be7-f721914cf1f1}" description="Azimuth drive of the solar aerostat: ideal torque (Fig 4.21) or two ducted fans + reaction wheel with the allocation of Fig 4.36 (Greenhalgh 2017, 4.3, 4.8); exact ZOH on 1 ms internal steps" author="aerostat-fmi contributors" version="0.1.0" generationTool="aerostat fmi-export 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="AzimuthDrive" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false">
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
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
      <DisplayUnit name="kN" factor="0.001"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N.m.s">
      <BaseUnit kg="1" m="2" s="-1"/>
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
    <Unit name="V/rad">
      <BaseUnit kg="1" m="2" s="-3" A="-1" rad="-1"/>
    </Unit>
    <Unit name="V.s2/rad">
      <BaseUnit kg="1" m="2" s="-1" A="-1" rad="-1"/>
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
  <DefaultExperiment startTime="0.0" stopTime="60.0" stepSize="0.01"/>
  <ModelVariables>
    <ScalarVariable name="mode" valueReference="0" description="0: pure torque, applied torque = demand (Fig 4.21); 1: two fans + reaction wheel (4.8.2-4.8.4)" causality="parameter" variability="fixed">
      <Integer min="0" max="1" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="inertia" valueReference="1" description="Aerostat inertia about the tether axis J (4.5.1)" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="1.0" max="1000000000000.0" start="32100000.0"/>
    </ScalarVariable>
    <ScalarVariable name="damping" valueReference="2" description="Viscous damping of the aerostat&apos;s azimuth rotation b (0 in Fig 4.21)" causality="parameter" variability="fixed">
      <Real unit="N.m.s/rad" min="0.0" max="1000000000000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="initial_azimuth" valueReference="3" description="Azimuth angle theta_a at the start time (default: the array on the Sun at the operating point, physics_core::operating_point)" causality="parameter" variability="fixed">
      <Real declaredType="Angle" unit="rad" min="-1000.0" max="1000.0" start="-3.016172736"/>
    </ScalarVariable>
    <ScalarVariable name="initial_rate" valueReference="4" description="Azimuth rate at the start time" causality="parameter" variability="fixed">
      <Real declaredType="AngularVelocity" unit="rad/s" min="-10.0" max="10.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="initial_wheel_speed" valueReference="5" description="Reaction wheel speed relative to the aerostat at the start time (mode 1)" causality="parameter" variability="fixed">
      <Real unit="rad/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="internal_step" valueReference="6" description="Internal step of the drive electronics and exact-ZOH integration (mode 1)" causality="parameter" variability="fixed">
      <Real unit="s" min="1e-6" max="1.0" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="wheel_inertia" valueReference="7" description="Reaction wheel inertia (4.8.3); the motor rotor inertia is added" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="1e-6" max="1000000.0" start="310.63"/>
    </ScalarVariable>
    <ScalarVariable name="wheel_supply_voltage" valueReference="8" description="Wheel motor supply: voltage clipped to +-this (Fig 4.35)" causality="parameter" variability="fixed">
      <Real declaredType="Voltage" unit="V" min="1.0" max="10000.0" start="48.0"/>
    </ScalarVariable>
    <ScalarVariable name="wheel_peak_torque" valueReference="9" description="Wheel motor peak torque; the drive limits the current to this / K_m (Table 4.6, 4.8.4)" causality="parameter" variability="fixed">
      <Real declaredType="Torque" unit="N.m" min="0.001" max="1000000.0" start="725.0"/>
    </ScalarVariable>
    <ScalarVariable name="wheel_max_speed" valueReference="10" description="Wheel speed at which it counts as saturated and is unloaded (150 rpm, 4.8.3-4.8.4)" causality="parameter" variability="fixed">
      <Real unit="rad/s" min="0.001" max="10000.0" start="15.707963267948966"/>
    </ScalarVariable>
    <ScalarVariable name="wheel_stop_speed" valueReference="11" description="Speed below which an unloading wheel counts as stopped and restarts (4.8.4)" causality="parameter" variability="fixed">
      <Real unit="rad/s" min="0.0" max="10000.0" start="0.010471975511965978"/>
    </ScalarVariable>
    <ScalarVariable name="wheel_motor_resistance" valueReference="12" description="Wheel motor armature resistance R (Table 4.6)" causality="parameter" variability="fixed">
      <Real unit="Ohm" min="1e-6" max="1000.0" start="0.096"/>
    </ScalarVariable>
    <ScalarVariable name="wheel_motor_inductance" valueReference="13" description="Wheel motor armature inductance L (Table 4.6)" causality="parameter" variability="fixed">
      <Real unit="H" min="1e-9" max="10.0" start="0.000989"/>
    </ScalarVariable>
    <ScalarVariable name="wheel_motor_torque_constant" valueReference="14" description="Wheel motor torque constant K_m (Table 4.6)" causality="parameter" variability="fixed">
      <Real unit="N.m/A" min="1e-6" max="1000.0" start="2.745"/>
    </ScalarVariable>
    <ScalarVariable name="wheel_motor_emf_constant" valueReference="15" description="Wheel motor back-emf constant (= K_m in SI)" causality="parameter" variability="fixed">
      <Real unit="V.s/rad" min="1e-6" max="1000.0" start="2.745"/>
    </ScalarVariable>
    <ScalarVariable name="wheel_motor_inertia" valueReference="16" description="Wheel motor rotor inertia (Table 4.6)" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="0.0" max="1000.0" start="0.053"/>
    </ScalarVariable>
    <ScalarVariable name="wheel_motor_damping" valueReference="17" description="Wheel motor viscous friction b (Table 4.6)" causality="parameter" variability="fixed">
      <Real unit="N.m.s/rad" min="0.0" max="1000.0" start="0.1564"/>
    </ScalarVariable>
    <ScalarVariable name="fan_motor_resistance" valueReference="18" description="Fan motor armature resistance R (Table 4.5)" causality="parameter" variability="fixed">
      <Real unit="Ohm" min="1e-6" max="1000.0" start="0.252"/>
    </ScalarVariable>
    <ScalarVariable name="fan_motor_inductance" valueReference="19" description="Fan motor armature inductance L (Table 4.5)" causality="parameter" variability="fixed">
      <Real unit="H" min="1e-9" max="10.0" start="0.0027"/>
    </ScalarVariable>
    <ScalarVariable name="fan_motor_torque_constant" valueReference="20" description="Fan motor torque constant K_m (Table 4.5)" causality="parameter" variability="fixed">
      <Real unit="N.m/A" min="1e-6" max="1000.0" start="2.1479"/>
    </ScalarVariable>
    <ScalarVariable name="fan_motor_emf_constant" valueReference="21" description="Fan motor back-emf constant (= K_m in SI)" causality="parameter" variability="fixed">
      <Real unit="V.s/rad" min="1e-6" max="1000.0" start="2.1479"/>
    </ScalarVariable>
    <ScalarVariable name="fan_motor_inertia" valueReference="22" description="Fan motor rotor inertia (Table 4.5)" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="1e-9" max="1000.0" start="0.32"/>
    </ScalarVariable>
    <ScalarVariable name="fan_motor_damping" valueReference="23" description="Fan motor loss factor b (Table 4.5)" causality="parameter" variability="fixed">
      <Real unit="N.m.s/rad" min="0.0" max="1000.0" start="0.995"/>
    </ScalarVariable>
    <ScalarVariable name="fan_load_damping" valueReference="24" description="Propeller load as extra loss on the motor shaft: b + this = 184.5 N m / 1600 rpm (4.8.2.2)" causality="parameter" variability="fixed">
      <Real unit="N.m.s/rad" min="0.0" max="1000.0" start="0.10615326251705104"/>
    </ScalarVariable>
    <ScalarVariable name="fan_load_inertia" valueReference="25" description="Propeller inertia reflected to the motor shaft (not given by the thesis: 0)" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="0.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fan_gear_ratio" valueReference="26" description="Gear ratio motor:propeller (83:10, 4.8.2.2)" causality="parameter" variability="fixed">
      <Real unit="1" min="0.001" max="1000.0" start="8.3"/>
    </ScalarVariable>
    <ScalarVariable name="fan_supply_voltage" valueReference="27" description="Fan motor supply: PID output clipped to [0, this] (forward rotation only; Table 4.5)" causality="parameter" variability="fixed">
      <Real declaredType="Voltage" unit="V" min="1.0" max="10000.0" start="420.0"/>
    </ScalarVariable>
    <ScalarVariable name="fan_current_limit" valueReference="28" description="Fan drive armature current limit; 0 = none (the thesis gives none)" causality="parameter" variability="fixed">
      <Real declaredType="Current" unit="A" min="0.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fan_min_speed" valueReference="29" description="Lowest running propeller speed, 60 % of the maximum (120 rpm, 4.8.2.2)" causality="parameter" variability="fixed">
      <Real unit="rad/s" min="0.0" max="1000.0" start="12.566370614359172"/>
    </ScalarVariable>
    <ScalarVariable name="fan_max_speed" valueReference="30" description="Highest propeller speed set-point (200 rpm, 4.8.2.1)" causality="parameter" variability="fixed">
      <Real unit="rad/s" min="0.001" max="1000.0" start="20.94395102393195"/>
    </ScalarVariable>
    <ScalarVariable name="fan_moment_arm" valueReference="31" description="Moment arm of each fan&apos;s thrust about the tether axis (32.5 m)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.001" max="1000.0" start="32.5"/>
    </ScalarVariable>
    <ScalarVariable name="propeller_radius" valueReference="32" description="Propeller radius r (3.45 m, 4.8.2.1)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.001" max="100.0" start="3.45"/>
    </ScalarVariable>
    <ScalarVariable name="air_density" valueReference="33" description="Air density in the thrust law of eq 4.49 (0.674, the thesis&apos; value at altitude)" causality="parameter" variability="fixed">
      <Real unit="kg/m3" min="1e-6" max="2.0" start="0.674"/>
    </ScalarVariable>
    <ScalarVariable name="thrust_coefficient_constant" valueReference="34" description="c1 of eq 4.48, C_T = c1 - c0/omega (0.322)" causality="parameter" variability="fixed">
      <Real unit="1" min="1e-6" max="10.0" start="0.322"/>
    </ScalarVariable>
    <ScalarVariable name="thrust_coefficient_speed" valueReference="35" description="c0 of eq 4.48, C_T = c1 - c0/omega (4.020 rad/s)" causality="parameter" variability="fixed">
      <Real unit="rad/s" min="0.0" max="1000.0" start="4.02"/>
    </ScalarVariable>
    <ScalarVariable name="fan_kp" valueReference="36" description="Fan speed PID proportional gain on the motor-shaft speed error (Fig 4.33)" causality="parameter" variability="fixed">
      <Real unit="V.s/rad" min="0.0" max="10000.0" start="2.0"/>
    </ScalarVariable>
    <ScalarVariable name="fan_ki" valueReference="37" description="Fan speed PID integral gain" causality="parameter" variability="fixed">
      <Real unit="V/rad" min="0.0" max="1000000.0" start="40.0"/>
    </ScalarVariable>
    <ScalarVariable name="fan_kd" valueReference="38" description="Fan speed PID derivative gain (on the measured speed, filtered)" causality="parameter" variability="fixed">
      <Real unit="V.s2/rad" min="0.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fan_derivative_filter" valueReference="39" description="Time constant of the PID derivative filter" causality="parameter" variability="fixed">
      <Real unit="s" min="0.0" max="10.0" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="wheel_only_below" valueReference="40" description="Demand below which the wheel alone acts (110 N m, Fig 4.36)" causality="parameter" variability="fixed">
      <Real declaredType="Torque" unit="N.m" min="0.0" max="1000000.0" start="110.0"/>
    </ScalarVariable>
    <ScalarVariable name="fans_only_above" valueReference="41" description="Demand above which the fans alone act (220 N m, Fig 4.36)" causality="parameter" variability="fixed">
      <Real declaredType="Torque" unit="N.m" min="0.0" max="1000000.0" start="220.0"/>
    </ScalarVariable>
    <ScalarVariable name="torque_demand" valueReference="42" description="Azimuth torque the controller asks for, positive in +theta_a" causality="input" variability="continuous">
      <Real declaredType="Torque" unit="N.m" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="disturbance_torque" valueReference="43" description="External torque on the aerostat about the tether axis, positive in +theta_a" causality="input" variability="continuous">
      <Real declaredType="Torque" unit="N.m" min="-1000000000.0" max="1000000000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="azimuth" valueReference="44" description="Azimuth theta_a: rotation of the aerostat about the tether axis (not wrapped)" causality="output" variability="continuous">
      <Real declaredType="Angle" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="azimuth_rate" valueReference="45" description="Azimuth rate d theta_a/dt" causality="output" variability="continuous">
      <Real declaredType="AngularVelocity" unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="applied_torque" valueReference="46" description="Total actuator torque on the aerostat (mode 0: the demand; mode 1: wheel reaction + fans)" causality="output" variability="continuous">
      <Real declaredType="Torque" unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="wheel_speed" valueReference="47" description="Reaction wheel speed relative to the aerostat (0 in mode 0)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="wheel_momentum" valueReference="48" description="Angular momentum stored in the wheel relative to the aerostat" causality="output" variability="continuous">
      <Real unit="N.m.s"/>
    </ScalarVariable>
    <ScalarVariable name="wheel_unloading" valueReference="49" description="Wheel saturated and being stopped (4.8.4)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="fan1_speed" valueReference="50" description="Propeller speed of fan 1 (thrust turns the aerostat in +theta_a)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="fan2_speed" valueReference="51" description="Propeller speed of fan 2 (thrust turns the aerostat in -theta_a)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="fan1_thrust" valueReference="52" description="Thrust of fan 1 (eq 4.49)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="fan2_thrust" valueReference="53" description="Thrust of fan 2 (eq 4.49)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="wheel_power" valueReference="54" description="Electrical power of the wheel motor v i (negative when regenerating)" causality="output" variability="continuous">
      <Real declaredType="Power" unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="fan1_power" valueReference="55" description="Electrical power of fan 1&apos;s motor v i" causality="output" variability="continuous">
      <Real declaredType="Power" unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="fan2_power" valueReference="56" description="Electrical power of fan 2&apos;s motor v i" causality="output" variability="continuous">
      <Real declaredType="Power" unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="total_power" valueReference="57" description="Sum of the three actuator powers (0 in mode 0)" causality="output" variability="continuous">
      <Real declaredType="Power" unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="energy" valueReference="58" description="Electrical energy drawn by the actuators since the start time" causality="output" variability="continuous">
      <Real unit="J"/>
    </ScalarVariable>
    <ScalarVariable name="wheel_torque" valueReference="59" description="Reaction torque of the wheel on the aerostat -(K_m i - b omega_w)" causality="output" variability="continuous">
      <Real declaredType="Torque" unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="fan_torque" valueReference="60" description="Torque of the two fans on the aerostat" causality="output" variability="continuous">
      <Real declaredType="Torque" unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="wheel_voltage" valueReference="61" description="Wheel motor voltage applied over the last internal step" causality="output" variability="continuous">
      <Real declaredType="Voltage" unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="wheel_current" valueReference="62" description="Wheel motor armature current" causality="output" variability="continuous">
      <Real declaredType="Current" unit="A"/>
    </ScalarVariable>
    <ScalarVariable name="fan1_setpoint" valueReference="63" description="Propeller speed set-point of fan 1 from the allocation" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="fan2_setpoint" valueReference="64" description="Propeller speed set-point of fan 2 from the allocation" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="fan1_current" valueReference="65" description="Fan 1 motor armature current" causality="output" variability="continuous">
      <Real declaredType="Current" unit="A"/>
    </ScalarVariable>
    <ScalarVariable name="fan2_current" valueReference="66" description="Fan 2 motor armature current" causality="output" variability="continuous">
      <Real declaredType="Current" unit="A"/>
    </ScalarVariable>
    <ScalarVariable name="unload_count" valueReference="67" description="Number of wheel unloading cycles started" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="fan1_failed" valueReference="68" description="Fan 1 failed: seized, no thrust, no power, from the next step (mode 1; default false)" causality="input" variability="discrete">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="fan2_failed" valueReference="69" description="Fan 2 failed: seized, no thrust, no power, from the next step (mode 1; default false)" causality="input" variability="discrete">
      <Boolean start="false"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="45" dependencies=""/>
      <Unknown index="46" dependencies=""/>
      <Unknown index="47" dependencies="43"/>
      <Unknown index="48" dependencies=""/>
      <Unknown index="49" dependencies=""/>
      <Unknown index="50" dependencies=""/>
      <Unknown index="51" dependencies=""/>
      <Unknown index="52" dependencies=""/>
      <Unknown index="53" dependencies=""/>
      <Unknown index="54" dependencies=""/>
      <Unknown index="55" dependencies=""/>
      <Unknown index="56" dependencies=""/>
      <Unknown index="57" dependencies=""/>
      <Unknown index="58" dependencies=""/>
      <Unknown index="59" dependencies=""/>
      <Unknown index="60" dependencies=""/>
      <Unknown index="61" dependencies=""/>
      <Unknown index="62" dependencies=""/>
      <Unknown index="63" dependencies=""/>
      <Unknown index="64" dependencies=""/>
      <Unknown index="65" dependencies=""/>
      <Unknown index="66" dependencies=""/>
      <Unknown index="67" dependencies=""/>
      <Unknown index="68" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="45" dependencies=""/>
      <Unknown index="46" dependencies=""/>
      <Unknown index="47" dependencies="43"/>
      <Unknown index="48" dependencies=""/>
      <Unknown index="49" dependencies=""/>
      <Unknown index="50" dependencies=""/>
      <Unknown index="51" dependencies=""/>
      <Unknown index="52" dependencies=""/>
      <Unknown index="53" dependencies=""/>
      <Unknown index="54" dependencies=""/>
      <Unknown index="55" dependencies=""/>
      <Unknown index="56" dependencies=""/>
      <Unknown index="57" dependencies=""/>
      <Unknown index="58" dependencies=""/>
      <Unknown index="59" dependencies=""/>
      <Unknown index="60" dependencies=""/>
      <Unknown index="61" dependencies=""/>
      <Unknown index="62" dependencies=""/>
      <Unknown index="63" dependencies=""/>
      <Unknown index="64" dependencies=""/>
      <Unknown index="65" dependencies=""/>
      <Unknown index="66" dependencies=""/>
      <Unknown index="67" dependencies=""/>
      <Unknown index="68" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
