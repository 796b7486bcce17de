<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="CircleReference" instantiationToken="{addcd95d-2883-b71c-0f36-d61dd127e8db}" description="Desired object trajectory of the bimanual circle task (Yang et al., IEEE TII 2017, eq. (45)): pose, velocity and acceleration; circle, line or figure-eight" author="The GANN bimanual FMU authors" version="0.1.0" copyright="Copyright (c) 2026 The GANN bimanual FMU authors" license="MIT" generationTool="fmi2-rs 0.1.0" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="CircleReference" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="rad/s"><BaseUnit s="-1" rad="1"/></Unit>
    <Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
    <Unit name="rad/s2"><BaseUnit s="-2" rad="1"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <EnumerationType name="Shape">
      <Item name="circle" value="0" description="the circle of eq. (45)"/>
      <Item name="line" value="1" description="a line along x"/>
      <Item name="figure_eight" value="2" description="a figure-eight, y = c_y + a_y sin 2 omega t"/>
    </EnumerationType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Why a call returned fmi2Error or fmi2Fatal (always reported)"/>
    <Category name="logStatusDiscard" description="Why a status request returned fmi2Discard"/>
    <Category name="logWarning" description="Warnings of the model"/>
    <Category name="logInfo" description="Information from the model"/>
    <Category name="logCalls" description="Every FMI function call with its scalar arguments"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="20" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="16" description="Simulation time (the FMI 3.0 independent variable; not readable by fmi3GetFloat64)" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="xd" valueReference="0" description="Desired object pose x_d, eq. (45), x/y/theta (m, m, rad)" causality="output" variability="continuous" initial="calculated">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="xd_dot" valueReference="3" description="Desired object velocity dx_d/dt (analytic), x/y/theta (m/s, m/s, rad/s)" causality="output" variability="continuous" initial="calculated">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="xd_ddot" valueReference="6" description="Desired object acceleration d2x_d/dt2 (analytic), x/y/theta (m/s2, m/s2, rad/s2)" causality="output" variability="continuous" initial="calculated">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="centre.x" valueReference="9" description="Centre c_x of the path" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.65"/>
    <Float64 name="centre.y" valueReference="10" description="Centre c_y of the path" causality="parameter" variability="fixed" initial="exact" unit="m" start="0"/>
    <Float64 name="amplitude.x" valueReference="11" description="Amplitude a_x along x" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.1"/>
    <Float64 name="amplitude.y" valueReference="12" description="Amplitude a_y along y (unused by the line)" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.12"/>
    <Float64 name="period" valueReference="13" description="Period 2 pi / omega of one lap, &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="s" min="0" start="5"/>
    <Float64 name="heading" valueReference="14" description="Constant desired heading theta_d" causality="parameter" variability="fixed" initial="exact" unit="rad" min="-3.141592653589793" max="3.141592653589793" start="0"/>
    <Enumeration name="shape" valueReference="15" description="0 = circle of eq. (45), 1 = line along x, 2 = figure-eight (y = c_y + a_y sin 2 omega t)" causality="parameter" variability="fixed" initial="exact" declaredType="Shape" min="0" max="2" start="0"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="0" dependencies=""/>
    <Output valueReference="3" dependencies=""/>
    <Output valueReference="6" dependencies=""/>
    <InitialUnknown valueReference="0" dependencies=""/>
    <InitialUnknown valueReference="3" dependencies=""/>
    <InitialUnknown valueReference="6" dependencies=""/>
  </ModelStructure>
</fmiModelDescription>
