<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="ConformanceTestModel" guid="{2a11f72b-3737-eed9-2bdf-3063214dfa7f}" description="First-order test model of the fmi-export conformance suite" author="aerostat-fmi contributors" version="0.1.0" generationTool="aerostat fmi-export 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="ConformanceTestModel" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false">
  </CoSimulation>
  <UnitDefinitions>
    <Unit name="s">
      <BaseUnit s="1"/>
      <DisplayUnit name="h" factor="0.0002777777777777778"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
      <DisplayUnit name="rpm" factor="9.549296585513721"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Errors: invalid calls, rejected values, failed steps"/>
    <Category name="logStatusWarning" description="Warnings: values clamped or suspicious but accepted"/>
    <Category name="logCalls" description="Every FMI function call with its arguments"/>
    <Category name="logEvents" description="Model events: saturation, mode switches, internal sub-steps"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="10.0" stepSize="0.01"/>
  <ModelVariables>
    <ScalarVariable name="k" valueReference="0" description="Decay rate (fixed)" causality="parameter" variability="fixed">
      <Real unit="rad/s" min="0.01" max="100.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="gain" valueReference="1" description="Output gain (tunable)" causality="parameter" variability="tunable">
      <Real min="-10.0" max="10.0" start="2.0"/>
    </ScalarVariable>
    <ScalarVariable name="u" valueReference="2" description="Forcing input" causality="input" variability="continuous">
      <Real min="-5.0" max="5.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="mode" valueReference="3" description="Magic: 13 discard, 99 error, 666 panic" causality="input" variability="discrete">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="enabled" valueReference="4" description="Forcing enabled" causality="input" variability="discrete">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="label" valueReference="5" description="A string parameter" causality="parameter" variability="fixed">
      <String start="default-label"/>
    </ScalarVariable>
    <ScalarVariable name="y" valueReference="6" description="gain * x + u" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="x" valueReference="7" description="State" causality="local" variability="continuous">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="pi" valueReference="8" description="A constant" causality="local" variability="constant">
      <Real start="3.25"/>
    </ScalarVariable>
    <ScalarVariable name="tau" valueReference="9" description="Time constant 1/k" causality="calculatedParameter" variability="fixed">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="x0" valueReference="10" description="Initial state" causality="parameter" variability="fixed">
      <Real min="-100.0" max="100.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="steps" valueReference="11" description="Successful steps" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="7" dependencies="3"/>
      <Unknown index="12"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="7" dependencies="2 3"/>
      <Unknown index="10"/>
      <Unknown index="12"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
