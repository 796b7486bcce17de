<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="BimanualPlant" instantiationToken="{2bd2d05c-0b1c-7b62-1566-ad0d3580351f}" description="Two planar Baxter arms (s0, e1, w1) holding one object through a compliant grasp, with joint friction and torque limits" author="The GANN bimanual FMU authors" version="0.1.0" copyright="Copyright (c) 2026 The GANN bimanual FMU authors" license="MIT" generationTool="fmi2-rs 0.1.0" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="BimanualPlant" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="rad/s"><BaseUnit s="-1" rad="1"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="kg"><BaseUnit kg="1"/></Unit>
    <Unit name="kg.m2"><BaseUnit kg="1" m="2"/></Unit>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="N.m"><BaseUnit kg="1" m="2" s="-2"/></Unit>
    <Unit name="J"><BaseUnit kg="1" m="2" s="-2"/></Unit>
    <Unit name="N/m"><BaseUnit kg="1" s="-2"/></Unit>
    <Unit name="N.s/m"><BaseUnit kg="1" s="-1"/></Unit>
    <Unit name="N.m/rad"><BaseUnit kg="1" m="2" s="-2" rad="-1"/></Unit>
    <Unit name="N.m.s/rad"><BaseUnit kg="1" m="2" s="-1" rad="-1"/></Unit>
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
    <Float64 name="time" valueReference="62" description="Simulation time (the FMI 3.0 independent variable; not readable by fmi3GetFloat64)" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="left.tau" valueReference="0" description="Commanded torque of left s0/e1/w1 (saturated to tau_max[k] by the plant)" causality="input" variability="continuous" unit="N.m" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="right.tau" valueReference="3" description="Commanded torque of right s0/e1/w1 (saturated to tau_max[k] by the plant)" causality="input" variability="continuous" unit="N.m" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="left.q" valueReference="6" description="Measured angle of left s0/e1/w1, q_1,k" causality="output" variability="continuous" initial="calculated" unit="rad">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="right.q" valueReference="9" description="Measured angle of right s0/e1/w1, q_2,k" causality="output" variability="continuous" initial="calculated" unit="rad">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="left.qd" valueReference="12" description="Velocity of left s0/e1/w1" causality="output" variability="continuous" initial="calculated" unit="rad/s">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="right.qd" valueReference="15" description="Velocity of right s0/e1/w1" causality="output" variability="continuous" initial="calculated" unit="rad/s">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="object.x" valueReference="18" description="True object position x (world frame)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="object.y" valueReference="19" description="True object position y (world frame)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="object.theta" valueReference="20" description="True object heading theta about z" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="object.vx" valueReference="21" description="True object velocity along x" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="object.vy" valueReference="22" description="True object velocity along y" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="object.omega" valueReference="23" description="True object angular velocity about z" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="left.f" valueReference="24" description="Internal force f_1 = (F_oe,1 - F_oe,2)/2 of eq. (5), x force/y force/moment about z at the object origin (N, N, N.m)" causality="output" variability="continuous" initial="calculated">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="right.f" valueReference="27" description="Internal force f_2 = -f_1, x force/y force/moment about z at the object origin (N, N, N.m)" causality="output" variability="continuous" initial="calculated">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="left.tau_applied" valueReference="30" description="Torque applied at left s0/e1/w1 after saturation" causality="output" variability="continuous" initial="calculated" unit="N.m">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="right.tau_applied" valueReference="33" description="Torque applied at right s0/e1/w1 after saturation" causality="output" variability="continuous" initial="calculated" unit="N.m">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="energy" valueReference="36" description="Kinetic energy of arms and object plus elastic energy of the grasps" causality="output" variability="continuous" initial="calculated" unit="J"/>
    <Float64 name="object.x0" valueReference="37" description="Initial object position x; joints start at its inverse kinematics" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.55"/>
    <Float64 name="object.y0" valueReference="38" description="Initial object position y" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.2"/>
    <Float64 name="object.theta0" valueReference="39" description="Initial object heading" causality="parameter" variability="fixed" initial="exact" unit="rad" min="-3.141592653589793" max="3.141592653589793" start="0.2"/>
    <Float64 name="object.mass" valueReference="40" description="Object mass (M_o of eq. (3)), &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="kg" min="0" start="0.1"/>
    <Float64 name="object.inertia" valueReference="41" description="Object inertia about z (M_o of eq. (3)), &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" min="0" start="0.000106"/>
    <Float64 name="grasp.k_lin" valueReference="42" description="Grasp translational stiffness, &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="N/m" min="0" start="2000"/>
    <Float64 name="grasp.d_lin" valueReference="43" description="Grasp translational damping" causality="parameter" variability="fixed" initial="exact" unit="N.s/m" min="0" start="20"/>
    <Float64 name="grasp.k_rot" valueReference="44" description="Grasp rotational stiffness, &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="N.m/rad" min="0" start="5"/>
    <Float64 name="grasp.d_rot" valueReference="45" description="Grasp rotational damping" causality="parameter" variability="fixed" initial="exact" unit="N.m.s/rad" min="0" start="0.05"/>
    <Float64 name="friction.viscous" valueReference="46" description="Viscous friction b of s0/e1/w1 (both arms)" causality="parameter" variability="fixed" initial="exact" unit="N.m.s/rad" min="0" start="0.7 0.7 0.7">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="friction.coulomb" valueReference="49" description="Coulomb friction tau_c of s0/e1/w1: tau_c tanh(qd/v_coulomb)" causality="parameter" variability="fixed" initial="exact" unit="N.m" min="0" start="1 1 0.3">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="friction.v_coulomb" valueReference="52" description="Velocity scale of the smoothed Coulomb friction, &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="rad/s" min="0" start="0.01"/>
    <Float64 name="tau_max" valueReference="53" description="Torque limit of s0/e1/w1 (both arms), &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="N.m" min="0" start="50 50 15">
      <Dimension start="3"/>
    </Float64>
    <Boolean name="encoder.quantize" valueReference="56" description="Quantize the measured joint angles to the encoder resolution" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Int32 name="encoder.bits" valueReference="57" description="Encoder resolution in bits per turn (Baxter: 14)" causality="parameter" variability="fixed" initial="exact" min="1" max="31" start="14"/>
    <Float64 name="h_internal" valueReference="58" description="Longest internal RK4 step; each communication step is split into equal substeps" causality="parameter" variability="fixed" initial="exact" unit="s" min="1e-6" max="0.01" start="0.00025"/>
    <Float64 name="object.vx0" valueReference="59" description="Initial object velocity along x; the arms start moving with it (dq/dt = J_i^-1 dx/dt)" causality="parameter" variability="fixed" initial="exact" unit="m/s" start="0"/>
    <Float64 name="object.vy0" valueReference="60" description="Initial object velocity along y" causality="parameter" variability="fixed" initial="exact" unit="m/s" start="0"/>
    <Float64 name="object.omega0" valueReference="61" description="Initial object angular velocity about z" causality="parameter" variability="fixed" initial="exact" unit="rad/s" start="0"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="6" dependencies=""/>
    <Output valueReference="9" dependencies=""/>
    <Output valueReference="12" dependencies=""/>
    <Output valueReference="15" dependencies=""/>
    <Output valueReference="18" dependencies=""/>
    <Output valueReference="19" dependencies=""/>
    <Output valueReference="20" dependencies=""/>
    <Output valueReference="21" dependencies=""/>
    <Output valueReference="22" dependencies=""/>
    <Output valueReference="23" dependencies=""/>
    <Output valueReference="24" dependencies=""/>
    <Output valueReference="27" dependencies=""/>
    <Output valueReference="30" dependencies="0"/>
    <Output valueReference="33" dependencies="3"/>
    <Output valueReference="36" dependencies=""/>
    <InitialUnknown valueReference="6" dependencies=""/>
    <InitialUnknown valueReference="9" dependencies=""/>
    <InitialUnknown valueReference="12" dependencies=""/>
    <InitialUnknown valueReference="15" dependencies=""/>
    <InitialUnknown valueReference="18" dependencies=""/>
    <InitialUnknown valueReference="19" dependencies=""/>
    <InitialUnknown valueReference="20" dependencies=""/>
    <InitialUnknown valueReference="21" dependencies=""/>
    <InitialUnknown valueReference="22" dependencies=""/>
    <InitialUnknown valueReference="23" dependencies=""/>
    <InitialUnknown valueReference="24" dependencies=""/>
    <InitialUnknown valueReference="27" dependencies=""/>
    <InitialUnknown valueReference="30" dependencies="0"/>
    <InitialUnknown valueReference="33" dependencies="3"/>
    <InitialUnknown valueReference="36" dependencies=""/>
  </ModelStructure>
</fmiModelDescription>
