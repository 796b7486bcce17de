<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="CircleReference" guid="{addcd95d-2883-b71c-0f36-d61dd127e8db}" description="Desired object trajectory of the bimanual circle task (Yang et al., IEEE TII 2017, eq. (45)): pose, velocity and acceleration; circle, line or figure-eight" author="The GANN bimanual FMU authors" version="0.1.0" copyright="Copyright (c) 2026 The GANN bimanual FMU authors" license="MIT" generationTool="fmi2-rs 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="CircleReference" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="rad/s"><BaseUnit s="-1" rad="1"/></Unit>
    <Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
    <Unit name="rad/s2"><BaseUnit s="-2" rad="1"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Why a call returned fmi2Error or fmi2Fatal (always reported)"/>
    <Category name="logStatusDiscard" description="Why a status request returned fmi2Discard"/>
    <Category name="logWarning" description="Warnings of the model"/>
    <Category name="logInfo" description="Information from the model"/>
    <Category name="logCalls" description="Every FMI function call with its scalar arguments"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="20" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="xd[1]" valueReference="0" description="Desired object pose x_d, eq. (45), x (m, m, rad)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="xd[2]" valueReference="1" description="Desired object pose x_d, eq. (45), y (m, m, rad)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="xd[3]" valueReference="2" description="Desired object pose x_d, eq. (45), theta (m, m, rad)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="xd_dot[1]" valueReference="3" description="Desired object velocity dx_d/dt (analytic), x (m/s, m/s, rad/s)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="xd_dot[2]" valueReference="4" description="Desired object velocity dx_d/dt (analytic), y (m/s, m/s, rad/s)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="xd_dot[3]" valueReference="5" description="Desired object velocity dx_d/dt (analytic), theta (m/s, m/s, rad/s)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="xd_ddot[1]" valueReference="6" description="Desired object acceleration d2x_d/dt2 (analytic), x (m/s2, m/s2, rad/s2)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="xd_ddot[2]" valueReference="7" description="Desired object acceleration d2x_d/dt2 (analytic), y (m/s2, m/s2, rad/s2)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="xd_ddot[3]" valueReference="8" description="Desired object acceleration d2x_d/dt2 (analytic), theta (m/s2, m/s2, rad/s2)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="centre.x" valueReference="9" description="Centre c_x of the path" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.65"/>
    </ScalarVariable>
    <ScalarVariable name="centre.y" valueReference="10" description="Centre c_y of the path" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="amplitude.x" valueReference="11" description="Amplitude a_x along x" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="amplitude.y" valueReference="12" description="Amplitude a_y along y (unused by the line)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.12"/>
    </ScalarVariable>
    <ScalarVariable name="period" valueReference="13" description="Period 2 pi / omega of one lap, &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="5"/>
    </ScalarVariable>
    <ScalarVariable name="heading" valueReference="14" description="Constant desired heading theta_d" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="-3.141592653589793" max="3.141592653589793" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="shape" valueReference="15" description="0 = circle of eq. (45), 1 = line along x, 2 = figure-eight (y = c_y + a_y sin 2 omega t)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="2" start="0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="1" dependencies=""/>
      <Unknown index="2" dependencies=""/>
      <Unknown index="3" dependencies=""/>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="1" dependencies=""/>
      <Unknown index="2" dependencies=""/>
      <Unknown index="3" dependencies=""/>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
