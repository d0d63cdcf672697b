<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Rich Model: every element" guid="{a73ba511-da6c-8ce5-80f4-59f2ac722f52}" description="A model using every element of FMI 2.0 &lt;modelDescription&gt; &amp; more" author="model-description tests" version="1.0" copyright="© 2025 Example &amp; Co" license="MIT OR Apache-2.0" generationTool="model-description" generationDateAndTime="2025-01-01T00:00:00Z" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="RichModel" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="1" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true"/>
  <UnitDefinitions>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="ft" factor="3.280839895013123"/>
      <DisplayUnit name="km" factor="0.001"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
      <DisplayUnit name="kt" factor="1.9438444924406046"/>
      <DisplayUnit name="km/h" factor="3.6"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="K">
      <BaseUnit K="1"/>
      <DisplayUnit name="degC" offset="-273.15"/>
    </Unit>
    <Unit name="degF">
      <BaseUnit K="1" factor="0.5555555555555556" offset="255.3722222222222"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
      <DisplayUnit name="h" factor="0.0002777777777777778"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="all">
      <BaseUnit kg="1" m="-3" s="2" A="-1" K="4" mol="1" cd="2" rad="-2" factor="2" offset="1"/>
    </Unit>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="W/m2"/>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Angle" description="plane angle">
      <Real quantity="Angle" unit="rad" displayUnit="deg" min="-3.141592653589793" max="3.141592653589793"/>
    </SimpleType>
    <SimpleType name="TemperatureDifference">
      <Real quantity="ThermodynamicTemperature" unit="K" relativeQuantity="true" min="0" max="INF" nominal="300" unbounded="true"/>
    </SimpleType>
    <SimpleType name="Count">
      <Integer quantity="Count" min="0" max="1000"/>
    </SimpleType>
    <SimpleType name="Switch" description="on/off">
      <Boolean/>
    </SimpleType>
    <SimpleType name="Label">
      <String/>
    </SimpleType>
    <SimpleType name="FlightPhase" description="phase of flight">
      <Enumeration quantity="Phase">
        <Item name="taxi" value="1"/>
        <Item name="climb" value="2" description="climbing"/>
        <Item name="cruise" value="3"/>
        <Item name="descent" value="-4"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Errors"/>
    <Category name="logStatusWarning" description="Warnings"/>
    <Category name="logEvents"/>
    <Category name="logCalls" description="Call trace"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="3600" tolerance="1e-7" stepSize="0.01"/>
  <ModelVariables>
    <ScalarVariable name="time" valueReference="0" causality="independent">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="env.g" valueReference="1" description="gravitational acceleration, as in the paper" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="9.81"/>
    </ScalarVariable>
    <ScalarVariable name="env.r_earth" valueReference="2" causality="parameter" variability="tunable">
      <Real unit="m" min="0" max="INF" start="6356766"/>
    </ScalarVariable>
    <ScalarVariable name="k_small" valueReference="3" causality="parameter" variability="fixed">
      <Real nominal="1e-300" start="1e-300"/>
    </ScalarVariable>
    <ScalarVariable name="mass0" valueReference="4" causality="calculatedParameter" variability="fixed">
      <Real unit="kg"/>
    </ScalarVariable>
    <ScalarVariable name="mass_guess" valueReference="5" causality="calculatedParameter" variability="tunable" initial="approx">
      <Real start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="thrust[1]" valueReference="6" causality="input">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="thrust[2]" valueReference="7" causality="input">
      <Real unit="N" start="-0"/>
    </ScalarVariable>
    <ScalarVariable name="gear" valueReference="0" causality="input" variability="discrete">
      <Boolean declaredType="Switch" start="false"/>
    </ScalarVariable>
    <ScalarVariable name="mode" valueReference="0" causality="input" variability="discrete">
      <Enumeration declaredType="FlightPhase" quantity="Phase" min="-4" max="3" start="2"/>
    </ScalarVariable>
    <ScalarVariable name="count_in" valueReference="1" causality="input" variability="discrete">
      <Integer declaredType="Count" start="3"/>
    </ScalarVariable>
    <ScalarVariable name="body.h" valueReference="8" causality="output" initial="exact">
      <Real quantity="Length" unit="m" displayUnit="ft" min="-500" max="30000" nominal="1000" start="1000"/>
    </ScalarVariable>
    <ScalarVariable name="der(body.h)" valueReference="9">
      <Real unit="m/s" derivative="12"/>
    </ScalarVariable>
    <ScalarVariable name="body.v" valueReference="10" initial="approx">
      <Real unit="m/s" displayUnit="kt" relativeQuantity="false" unbounded="false" start="100"/>
    </ScalarVariable>
    <ScalarVariable name="der(body.v)" valueReference="11">
      <Real unit="m/s2" derivative="14"/>
    </ScalarVariable>
    <ScalarVariable name="body.gamma" valueReference="12" causality="output">
      <Real declaredType="Angle"/>
    </ScalarVariable>
    <ScalarVariable name="phase" valueReference="2" causality="output" variability="discrete" initial="exact">
      <Enumeration declaredType="FlightPhase" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="n_steps" valueReference="3" causality="output" variability="discrete">
      <Integer min="0"/>
    </ScalarVariable>
    <ScalarVariable name="stalled" valueReference="1" causality="output" variability="discrete" initial="approx">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="pi" valueReference="13" causality="output" variability="constant">
      <Real start="3.141592653589793"/>
    </ScalarVariable>
    <ScalarVariable name="version" valueReference="0" variability="constant">
      <String declaredType="Label" start="1.0 &lt;beta&gt; &amp; &quot;quoted&quot; &apos;single&apos;"/>
    </ScalarVariable>
    <ScalarVariable name="label" valueReference="1" variability="fixed">
      <String/>
    </ScalarVariable>
    <ScalarVariable name="tunable_local" valueReference="14" variability="tunable" initial="approx">
      <Real start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="disc_local" valueReference="4" variability="discrete" initial="exact">
      <Integer min="-10" max="10" start="-7"/>
    </ScalarVariable>
    <ScalarVariable name="body.&apos;quoted name #1&apos;" valueReference="15" description="line one&#10;line two&#9;and a tab; &lt;tag&gt; &amp; &quot;quotes&quot;" initial="approx">
      <Real start="1e-7"/>
    </ScalarVariable>
    <ScalarVariable name="T_total" valueReference="16" causality="output" initial="approx">
      <Real declaredType="TemperatureDifference" displayUnit="degC" start="288.15"/>
    </ScalarVariable>
    <ScalarVariable name="fixed_local" valueReference="17" variability="fixed">
      <Real min="-INF" max="1.7976931348623157e308"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="12" dependencies="12" dependenciesKind="constant"/>
      <Unknown index="16" dependencies="7 8 12 14" dependenciesKind="dependent dependent fixed tunable"/>
      <Unknown index="17"/>
      <Unknown index="18" dependencies="1" dependenciesKind="dependent"/>
      <Unknown index="19" dependencies=""/>
      <Unknown index="20" dependencies="" dependenciesKind=""/>
      <Unknown index="26" dependencies="9 10 11" dependenciesKind="discrete discrete dependent"/>
    </Outputs>
    <Derivatives>
      <Unknown index="13" dependencies="14" dependenciesKind="constant"/>
      <Unknown index="15" dependencies="1 7 8 12 14"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="5" dependencies="2 3" dependenciesKind="dependent constant"/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="13" dependencies="7 8"/>
      <Unknown index="14"/>
      <Unknown index="15" dependencies="1 2 7 8 12"/>
      <Unknown index="16" dependencies="12"/>
      <Unknown index="18" dependencies=""/>
      <Unknown index="19" dependencies=""/>
      <Unknown index="26" dependencies="9 10 11 17 24"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
