<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Tether" guid="{b8f9dbdc-5d5c-c8f7-6d96-cdb131c99f9a}" description="Tether of the solar aerostat (Greenhalgh 2017 2.2.6, 2.3, 4.5): static shape (eqs 2.12-2.18) or 3-D lumped-mass dynamics, ISA air and shared mean-wind profile" author="aerostat-fmi contributors" version="0.1.0" generationTool="aerostat fmi-export 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="Tether" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false">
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
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="kg/m">
      <BaseUnit kg="1" m="-1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
      <DisplayUnit name="kN" factor="0.001"/>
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
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Errors: invalid calls, rejected values, failed steps"/>
    <Category name="logStatusWarning" description="Warnings: values clamped or suspicious but accepted"/>
    <Category name="logCalls" description="Every FMI function call with its arguments"/>
    <Category name="logEvents" description="Model events: saturation, mode switches, internal sub-steps"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="600.0" stepSize="0.1"/>
  <ModelVariables>
    <ScalarVariable name="mode" valueReference="0" description="0 static (eqs 2.12-2.18 re-solved when inputs change), 1 dynamic lumped-mass model started at the static solution" causality="parameter" variability="fixed">
      <Integer min="0" max="1" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="element_count" valueReference="1" description="Number of tether elements N (N+1 nodes; 50 as Redi)" causality="parameter" variability="fixed">
      <Integer min="2" max="1000" start="50"/>
    </ScalarVariable>
    <ScalarVariable name="length" valueReference="2" description="Unstretched tether length (Table 2.1: 6000 m)" causality="parameter" variability="fixed">
      <Real unit="m" min="1.0" max="100000.0" start="6000.0"/>
    </ScalarVariable>
    <ScalarVariable name="diameter" valueReference="3" description="Tether diameter, aerodynamic and equivalent solid (baseline 21.0 mm: Kevlar by eq 2.33 f_s=3 + 2 Al conductors by eq 2.25 at 10 kV)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0001" max="1.0" start="0.020993100594698354"/>
    </ScalarVariable>
    <ScalarVariable name="youngs_modulus" valueReference="4" description="Young&apos;s modulus on the solid area pi d^2/4 (eq 2.14; baseline 104 GPa = Kevlar 112 GPa + Al 69 GPa, assumed)" causality="parameter" variability="fixed">
      <Real unit="Pa" min="1000000.0" max="10000000000000.0" start="103592134599.03004"/>
    </ScalarVariable>
    <ScalarVariable name="linear_density" valueReference="5" description="Mass per unit unstretched length (Table 2.1: 34.2 kN / (g 6000 m) = 0.581 kg/m)" causality="parameter" variability="fixed">
      <Real unit="kg/m" min="0.0001" max="100.0" start="0.5812382413974192"/>
    </ScalarVariable>
    <ScalarVariable name="axial_damping" valueReference="6" description="Kelvin-Voigt retardation time eta of the axial force T = YA (eps + eta deps/dt), dynamic mode (assumed 2 ms)" causality="parameter" variability="fixed">
      <Real unit="s" min="0.0" max="10.0" start="0.002"/>
    </ScalarVariable>
    <ScalarVariable name="normal_drag_coefficient" valueReference="7" description="Tether cross-flow coefficient, 1.1 in C_L = 1.1 cos sin, C_D = 0.02 + 1.1 sin^3 (eq 2.17)" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" max="10.0" start="1.1"/>
    </ScalarVariable>
    <ScalarVariable name="friction_drag_coefficient" valueReference="8" description="Tether skin-friction drag coefficient, 0.02 in C_D (eq 2.17)" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" max="1.0" start="0.02"/>
    </ScalarVariable>
    <ScalarVariable name="aerostat_radius" valueReference="9" description="Aerostat (sphere) radius; drag area pi r^2 (Table 2.1: 32.5 m, 3318 m2)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.1" max="1000.0" start="32.5"/>
    </ScalarVariable>
    <ScalarVariable name="aerostat_drag_coefficient" valueReference="10" description="Aerostat drag coefficient C_DB on pi r^2 (eq 2.12: 0.2)" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" max="10.0" start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="aerostat_mass" valueReference="11" description="Aerostat mass without tether, dynamic mode ((950 - 319.2) kN / g = 64.3 t)" causality="parameter" variability="fixed">
      <Real unit="kg" min="1.0" max="100000000.0" start="64323.69871464772"/>
    </ScalarVariable>
    <ScalarVariable name="added_mass_coefficient" valueReference="12" description="Aerostat added mass = C_a rho (4/3) pi r^3, dynamic mode (0.5, sphere)" causality="parameter" variability="fixed">
      <Real unit="1" min="0.0" max="10.0" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="wind_reference_altitude" valueReference="13" description="Altitude at which the wind_speed input is given (6000 m); the profile gives the shape" causality="parameter" variability="fixed">
      <Real unit="m" min="1.0" max="20000.0" start="6000.0"/>
    </ScalarVariable>
    <ScalarVariable name="wind_profile" valueReference="14" description="Mean-wind shape: 0 shared atmosphere library (power law 0.3, as the Atmosphere FMU), 1 tether crate (power law 1/7), 2 uniform" causality="parameter" variability="fixed">
      <Integer min="0" max="2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="tether_aerodynamics" valueReference="15" description="Static mode: include the tether lift and drag of eq 2.17 (off + stretching off = catenary eq 2.11)" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="stretching" valueReference="16" description="Static mode: include the Hooke stretching of eq 2.14" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="static_tolerance" valueReference="17" description="Shooting tolerance: distance of the ground node from the anchor (eq 2.18)" causality="parameter" variability="fixed">
      <Real unit="m" min="1e-12" max="100.0" start="1e-6"/>
    </ScalarVariable>
    <ScalarVariable name="max_substep" valueReference="18" description="Dynamic mode: upper bound of the internal step (0 = automatic, half the explicit stability limit: 6.7 ms for the baseline)" causality="parameter" variability="fixed">
      <Real unit="s" min="0.0" max="10.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="gust_amplitude" valueReference="19" description="Peak of the built-in along-track gust added to gust_speed (0 = none; 10.5 m/s in 4.5.2)" causality="parameter" variability="fixed">
      <Real unit="m/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="gust_onset" valueReference="20" description="FMU time at which the built-in gust starts" causality="parameter" variability="fixed">
      <Real unit="s" min="-1000000000.0" max="1000000000.0" start="60.0"/>
    </ScalarVariable>
    <ScalarVariable name="gust_rise" valueReference="21" description="Rise time of the built-in gust, 1 - cos shape (300 s: calibrated to Fig 4.8&apos;s peak, the thesis gives no history)" causality="parameter" variability="fixed">
      <Real unit="s" min="0.001" max="1000000.0" start="300.0"/>
    </ScalarVariable>
    <ScalarVariable name="gust_hold" valueReference="22" description="Time the built-in gust is held at its peak" causality="parameter" variability="fixed">
      <Real unit="s" min="0.0" max="1000000.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="gust_fall" valueReference="23" description="Fall time of the built-in gust, 1 - cos shape" causality="parameter" variability="fixed">
      <Real unit="s" min="0.001" max="1000000.0" start="300.0"/>
    </ScalarVariable>
    <ScalarVariable name="net_lift" valueReference="24" description="Net lift of the aerostat L = B - w (with lift_offset = 0; eq 2.12; Table 2.1: free lift 285 kN + tether 34.2 kN), or its buoyancy B with lift_offset = w, weight w WITHOUT the tether (start: Thermal.net_buoyancy at the operating point)" causality="input" variability="continuous">
      <Real unit="N" min="-100000000.0" max="100000000.0" start="708506.5027"/>
    </ScalarVariable>
    <ScalarVariable name="wind_speed" valueReference="25" description="Mean wind speed AT wind_reference_altitude (not at the aerostat); 20.1 m/s at 6 km (4.8.2)" causality="input" variability="continuous">
      <Real unit="m/s" min="0.0" max="200.0" start="20.1"/>
    </ScalarVariable>
    <ScalarVariable name="wind_direction" valueReference="26" description="Direction the wind comes FROM, clockwise from North (pi = from the South: aerostat blown North, +x; start 0, the midsummer day&apos;s northerly)" causality="input" variability="continuous">
      <Real declaredType="Angle" unit="rad" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="gust_speed" valueReference="27" description="Along-track gust velocity added to the mean wind at all altitudes (plus the built-in gust)" causality="input" variability="continuous">
      <Real unit="m/s" min="-200.0" max="200.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="top_vector_x" valueReference="28" description="Unit vector a of the uppermost tether element, North component (global axes x North, y West, z up; points up to the aerostat)" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="top_vector_y" valueReference="29" description="Unit vector a, West component" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="top_vector_z" valueReference="30" description="Unit vector a, up component" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="inclination" valueReference="31" description="Inclination of a to the vertical, acos(a_z) (4.5.1: 15.25 deg in the mean wind)" causality="output" variability="continuous">
      <Real declaredType="Angle" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="inclination_deg" valueReference="32" description="The same inclination in degrees (for plots)" causality="output" variability="continuous">
      <Real unit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="tension_top" valueReference="33" description="Tether tension at the aerostat (2.2.6.2.2: 336 kN)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="tension_ground" valueReference="34" description="Tether tension at the anchor" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="along_track" valueReference="35" description="Aerostat offset downwind of the anchor (horizontal, along the wind direction)" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="lateral" valueReference="36" description="Aerostat lateral offset, + to the left looking downwind" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="altitude" valueReference="37" description="Aerostat altitude above the anchor" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="position_x" valueReference="38" description="Aerostat position, North (global axes, origin at the anchor)" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="position_y" valueReference="39" description="Aerostat position, West" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="position_z" valueReference="40" description="Aerostat position, up (= altitude)" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="gust_total" valueReference="41" description="Along-track gust applied: gust_speed + built-in gust (dynamic mode: at the middle of the last 0.1 s input chunk)" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="internal_step" valueReference="42" description="Dynamic mode: internal integration step of the last do_step (0 in static mode)" causality="output" variability="continuous">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="lift_offset" valueReference="43" description="Subtracted from the net_lift input: net lift used = net_lift - lift_offset (0 = net_lift is L of eq 2.12; default the fixed weight without tether, as net_lift carries Thermal.net_buoyancy in the coupled aerostat: physics_core::operating_point)" causality="parameter" variability="fixed">
      <Real unit="N" min="-100000000.0" max="100000000.0" start="348288.6"/>
    </ScalarVariable>
    <ScalarVariable name="length_change" valueReference="44" description="Winch: change of the unstretched length from `length` (m; a reel-in is negative). Static mode: the shape is re-solved for length + length_change; dynamic mode: fixed at its initialisation value" causality="input" variability="discrete">
      <Real unit="m" min="-100000.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="29" dependencies="25 26 27 28"/>
      <Unknown index="30" dependencies="25 26 27 28"/>
      <Unknown index="31" dependencies="25 26 27 28"/>
      <Unknown index="32" dependencies="25 26 27 28"/>
      <Unknown index="33" dependencies="25 26 27 28"/>
      <Unknown index="34" dependencies="25 26 27 28"/>
      <Unknown index="35" dependencies="25 26 27 28"/>
      <Unknown index="36" dependencies="25 26 27 28"/>
      <Unknown index="37" dependencies="25 26 27 28"/>
      <Unknown index="38" dependencies="25 26 27 28"/>
      <Unknown index="39" dependencies="25 26 27 28"/>
      <Unknown index="40" dependencies="25 26 27 28"/>
      <Unknown index="41" dependencies="25 26 27 28"/>
      <Unknown index="42" dependencies="28"/>
      <Unknown index="43" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="29" dependencies="25 26 27 28"/>
      <Unknown index="30" dependencies="25 26 27 28"/>
      <Unknown index="31" dependencies="25 26 27 28"/>
      <Unknown index="32" dependencies="25 26 27 28"/>
      <Unknown index="33" dependencies="25 26 27 28"/>
      <Unknown index="34" dependencies="25 26 27 28"/>
      <Unknown index="35" dependencies="25 26 27 28"/>
      <Unknown index="36" dependencies="25 26 27 28"/>
      <Unknown index="37" dependencies="25 26 27 28"/>
      <Unknown index="38" dependencies="25 26 27 28"/>
      <Unknown index="39" dependencies="25 26 27 28"/>
      <Unknown index="40" dependencies="25 26 27 28"/>
      <Unknown index="41" dependencies="25 26 27 28"/>
      <Unknown index="42" dependencies="28"/>
      <Unknown index="43" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
