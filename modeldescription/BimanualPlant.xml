<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="BimanualPlant" guid="{42929079-a478-5fa7-7c4d-2ea6f93775b4}" description="Two planar Baxter arms (s0, e1, w1) holding one object through a compliant grasp, with joint friction and torque limits" author="The GANN bimanual FMU authors" version="0.1.0" copyright="Copyright (c) 2026 The GANN bimanual FMU authors" license="MIT" generationTool="fmi2-rs 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="BimanualPlant" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <ScalarVariable name="left.tau[1]" valueReference="0" description="Commanded torque of left s0 (saturated to tau_max[1] by the plant)" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="left.tau[2]" valueReference="1" description="Commanded torque of left e1 (saturated to tau_max[2] by the plant)" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="left.tau[3]" valueReference="2" description="Commanded torque of left w1 (saturated to tau_max[3] by the plant)" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="right.tau[1]" valueReference="3" description="Commanded torque of right s0 (saturated to tau_max[1] by the plant)" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="right.tau[2]" valueReference="4" description="Commanded torque of right e1 (saturated to tau_max[2] by the plant)" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="right.tau[3]" valueReference="5" description="Commanded torque of right w1 (saturated to tau_max[3] by the plant)" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="left.q[1]" valueReference="6" description="Measured angle of left s0, q_1,1" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="left.q[2]" valueReference="7" description="Measured angle of left e1, q_1,2" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="left.q[3]" valueReference="8" description="Measured angle of left w1, q_1,3" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="right.q[1]" valueReference="9" description="Measured angle of right s0, q_2,1" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="right.q[2]" valueReference="10" description="Measured angle of right e1, q_2,2" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="right.q[3]" valueReference="11" description="Measured angle of right w1, q_2,3" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="left.qd[1]" valueReference="12" description="Velocity of left s0" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="left.qd[2]" valueReference="13" description="Velocity of left e1" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="left.qd[3]" valueReference="14" description="Velocity of left w1" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="right.qd[1]" valueReference="15" description="Velocity of right s0" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="right.qd[2]" valueReference="16" description="Velocity of right e1" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="right.qd[3]" valueReference="17" description="Velocity of right w1" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="object.x" valueReference="18" description="True object position x (world frame)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="object.y" valueReference="19" description="True object position y (world frame)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="object.theta" valueReference="20" description="True object heading theta about z" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="object.vx" valueReference="21" description="True object velocity along x" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="object.vy" valueReference="22" description="True object velocity along y" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="object.omega" valueReference="23" description="True object angular velocity about z" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="left.f[1]" valueReference="24" description="Internal force f_1 = (F_oe,1 - F_oe,2)/2 of eq. (5), x force (N, N, N.m)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="left.f[2]" valueReference="25" description="Internal force f_1 = (F_oe,1 - F_oe,2)/2 of eq. (5), y force (N, N, N.m)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="left.f[3]" valueReference="26" description="Internal force f_1 = (F_oe,1 - F_oe,2)/2 of eq. (5), moment about z at the object origin (N, N, N.m)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="right.f[1]" valueReference="27" description="Internal force f_2 = -f_1, x force (N, N, N.m)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="right.f[2]" valueReference="28" description="Internal force f_2 = -f_1, y force (N, N, N.m)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="right.f[3]" valueReference="29" description="Internal force f_2 = -f_1, moment about z at the object origin (N, N, N.m)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="left.tau_applied[1]" valueReference="30" description="Torque applied at left s0 after saturation" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="left.tau_applied[2]" valueReference="31" description="Torque applied at left e1 after saturation" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="left.tau_applied[3]" valueReference="32" description="Torque applied at left w1 after saturation" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="right.tau_applied[1]" valueReference="33" description="Torque applied at right s0 after saturation" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="right.tau_applied[2]" valueReference="34" description="Torque applied at right e1 after saturation" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="right.tau_applied[3]" valueReference="35" description="Torque applied at right w1 after saturation" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="energy" valueReference="36" description="Kinetic energy of arms and object plus elastic energy of the grasps" causality="output" variability="continuous" initial="calculated">
      <Real unit="J"/>
    </ScalarVariable>
    <ScalarVariable name="object.x0" valueReference="37" description="Initial object position x; joints start at its inverse kinematics" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-2" max="2" start="0.55"/>
    </ScalarVariable>
    <ScalarVariable name="object.y0" valueReference="38" description="Initial object position y" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-2" max="2" start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="object.theta0" valueReference="39" description="Initial object heading" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="-3.141592653589793" max="3.141592653589793" start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="object.mass" valueReference="40" description="Object mass (M_o of eq. (3)), &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0.005" max="10" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="object.inertia" valueReference="41" description="Object inertia about z (M_o of eq. (3)), &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="2.5e-5" max="1" start="0.000106"/>
    </ScalarVariable>
    <ScalarVariable name="grasp.k_lin" valueReference="42" description="Grasp translational stiffness, &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m" min="1" max="1000000" start="2000"/>
    </ScalarVariable>
    <ScalarVariable name="grasp.d_lin" valueReference="43" description="Grasp translational damping" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" min="0" max="150" start="20"/>
    </ScalarVariable>
    <ScalarVariable name="grasp.k_rot" valueReference="44" description="Grasp rotational stiffness, &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0.001" max="10000" start="5"/>
    </ScalarVariable>
    <ScalarVariable name="grasp.d_rot" valueReference="45" description="Grasp rotational damping" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0" max="0.35" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="friction.viscous[1]" valueReference="46" description="Viscous friction b of s0 (both arms)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0" max="100" start="0.7"/>
    </ScalarVariable>
    <ScalarVariable name="friction.viscous[2]" valueReference="47" description="Viscous friction b of e1 (both arms)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0" max="100" start="0.7"/>
    </ScalarVariable>
    <ScalarVariable name="friction.viscous[3]" valueReference="48" description="Viscous friction b of w1 (both arms)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0" max="100" start="0.7"/>
    </ScalarVariable>
    <ScalarVariable name="friction.coulomb[1]" valueReference="49" description="Coulomb friction tau_c of s0: tau_c tanh(qd/v_coulomb)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" min="0" max="100" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="friction.coulomb[2]" valueReference="50" description="Coulomb friction tau_c of e1: tau_c tanh(qd/v_coulomb)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" min="0" max="100" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="friction.coulomb[3]" valueReference="51" description="Coulomb friction tau_c of w1: tau_c tanh(qd/v_coulomb)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" min="0" max="100" start="0.3"/>
    </ScalarVariable>
    <ScalarVariable name="friction.v_coulomb" valueReference="52" description="Velocity scale of the smoothed Coulomb friction, &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0001" max="10" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="tau_max[1]" valueReference="53" description="Torque limit of s0 (both arms), &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" min="0.001" max="1000" start="50"/>
    </ScalarVariable>
    <ScalarVariable name="tau_max[2]" valueReference="54" description="Torque limit of e1 (both arms), &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" min="0.001" max="1000" start="50"/>
    </ScalarVariable>
    <ScalarVariable name="tau_max[3]" valueReference="55" description="Torque limit of w1 (both arms), &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" min="0.001" max="1000" start="15"/>
    </ScalarVariable>
    <ScalarVariable name="encoder.quantize" valueReference="56" description="Quantize the measured joint angles to the encoder resolution" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="encoder.bits" valueReference="57" description="Encoder resolution in bits per turn (Baxter: 14)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="31" start="14"/>
    </ScalarVariable>
    <ScalarVariable name="h_internal" valueReference="58" description="Longest internal RK4 step; each communication step is split into equal substeps" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="1e-6" max="0.001" start="0.00025"/>
    </ScalarVariable>
    <ScalarVariable name="object.vx0" valueReference="59" description="Initial object velocity along x; the arms start moving with it (dq/dt = J_i^-1 dx/dt)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="-10" max="10" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="object.vy0" valueReference="60" description="Initial object velocity along y" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="-10" max="10" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="object.omega0" valueReference="61" description="Initial object angular velocity about z" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="-20" max="20" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="left.link1.length" valueReference="62" description="Link vector of left link 1 (s0 to e1), component along the link heading, &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.001" max="2" start="0.43342"/>
    </ScalarVariable>
    <ScalarVariable name="left.link1.offset" valueReference="63" description="Link vector of left link 1, lateral component (to the left of the heading)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1" max="1" start="-0.069"/>
    </ScalarVariable>
    <ScalarVariable name="left.link1.mass" valueReference="64" description="Mass of left link 1 (in M_i of eq. (2)), &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0.001" max="200" start="13.24024"/>
    </ScalarVariable>
    <ScalarVariable name="left.link1.com_along" valueReference="65" description="Centre of mass of left link 1 from joint s0, along the heading" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-2" max="2" start="0.15579"/>
    </ScalarVariable>
    <ScalarVariable name="left.link1.com_lateral" valueReference="66" description="Centre of mass of left link 1 from joint s0, lateral" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1" max="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="left.link1.inertia" valueReference="67" description="Inertia of left link 1 about its centre of mass (z), &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="1e-6" max="50" start="0.367794"/>
    </ScalarVariable>
    <ScalarVariable name="left.link2.length" valueReference="68" description="Link vector of left link 2 (e1 to w1), component along the link heading, &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.001" max="2" start="0.37429"/>
    </ScalarVariable>
    <ScalarVariable name="left.link2.offset" valueReference="69" description="Link vector of left link 2, lateral component (to the left of the heading)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1" max="1" start="-0.01"/>
    </ScalarVariable>
    <ScalarVariable name="left.link2.mass" valueReference="70" description="Mass of left link 2 (in M_i of eq. (2)), &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0.001" max="200" start="4.31891"/>
    </ScalarVariable>
    <ScalarVariable name="left.link2.com_along" valueReference="71" description="Centre of mass of left link 2 from joint e1, along the heading" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-2" max="2" start="0.139"/>
    </ScalarVariable>
    <ScalarVariable name="left.link2.com_lateral" valueReference="72" description="Centre of mass of left link 2 from joint e1, lateral" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1" max="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="left.link2.inertia" valueReference="73" description="Inertia of left link 2 about its centre of mass (z), &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="1e-6" max="50" start="0.076794"/>
    </ScalarVariable>
    <ScalarVariable name="left.link3.length" valueReference="74" description="Link vector of left link 3 (w1 to the grasp point), component along the link heading, &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.001" max="2" start="0.254525"/>
    </ScalarVariable>
    <ScalarVariable name="left.link3.offset" valueReference="75" description="Link vector of left link 3, lateral component (to the left of the heading)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1" max="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="left.link3.mass" valueReference="76" description="Mass of left link 3 (in M_i of eq. (2)), &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0.001" max="200" start="2.15237"/>
    </ScalarVariable>
    <ScalarVariable name="left.link3.com_along" valueReference="77" description="Centre of mass of left link 3 from joint w1, along the heading" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-2" max="2" start="0.08619"/>
    </ScalarVariable>
    <ScalarVariable name="left.link3.com_lateral" valueReference="78" description="Centre of mass of left link 3 from joint w1, lateral" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1" max="1" start="-0.00651"/>
    </ScalarVariable>
    <ScalarVariable name="left.link3.inertia" valueReference="79" description="Inertia of left link 3 about its centre of mass (z), &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="1e-6" max="50" start="0.011053"/>
    </ScalarVariable>
    <ScalarVariable name="right.link1.length" valueReference="80" description="Link vector of right link 1 (s0 to e1), component along the link heading, &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.001" max="2" start="0.43342"/>
    </ScalarVariable>
    <ScalarVariable name="right.link1.offset" valueReference="81" description="Link vector of right link 1, lateral component (to the left of the heading)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1" max="1" start="0.069"/>
    </ScalarVariable>
    <ScalarVariable name="right.link1.mass" valueReference="82" description="Mass of right link 1 (in M_i of eq. (2)), &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0.001" max="200" start="13.24024"/>
    </ScalarVariable>
    <ScalarVariable name="right.link1.com_along" valueReference="83" description="Centre of mass of right link 1 from joint s0, along the heading" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-2" max="2" start="0.15579"/>
    </ScalarVariable>
    <ScalarVariable name="right.link1.com_lateral" valueReference="84" description="Centre of mass of right link 1 from joint s0, lateral" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1" max="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="right.link1.inertia" valueReference="85" description="Inertia of right link 1 about its centre of mass (z), &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="1e-6" max="50" start="0.367794"/>
    </ScalarVariable>
    <ScalarVariable name="right.link2.length" valueReference="86" description="Link vector of right link 2 (e1 to w1), component along the link heading, &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.001" max="2" start="0.37429"/>
    </ScalarVariable>
    <ScalarVariable name="right.link2.offset" valueReference="87" description="Link vector of right link 2, lateral component (to the left of the heading)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1" max="1" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="right.link2.mass" valueReference="88" description="Mass of right link 2 (in M_i of eq. (2)), &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0.001" max="200" start="4.31891"/>
    </ScalarVariable>
    <ScalarVariable name="right.link2.com_along" valueReference="89" description="Centre of mass of right link 2 from joint e1, along the heading" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-2" max="2" start="0.139"/>
    </ScalarVariable>
    <ScalarVariable name="right.link2.com_lateral" valueReference="90" description="Centre of mass of right link 2 from joint e1, lateral" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1" max="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="right.link2.inertia" valueReference="91" description="Inertia of right link 2 about its centre of mass (z), &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="1e-6" max="50" start="0.076794"/>
    </ScalarVariable>
    <ScalarVariable name="right.link3.length" valueReference="92" description="Link vector of right link 3 (w1 to the grasp point), component along the link heading, &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.001" max="2" start="0.254525"/>
    </ScalarVariable>
    <ScalarVariable name="right.link3.offset" valueReference="93" description="Link vector of right link 3, lateral component (to the left of the heading)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1" max="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="right.link3.mass" valueReference="94" description="Mass of right link 3 (in M_i of eq. (2)), &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0.001" max="200" start="2.15237"/>
    </ScalarVariable>
    <ScalarVariable name="right.link3.com_along" valueReference="95" description="Centre of mass of right link 3 from joint w1, along the heading" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-2" max="2" start="0.08619"/>
    </ScalarVariable>
    <ScalarVariable name="right.link3.com_lateral" valueReference="96" description="Centre of mass of right link 3 from joint w1, lateral" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1" max="1" start="0.00651"/>
    </ScalarVariable>
    <ScalarVariable name="right.link3.inertia" valueReference="97" description="Inertia of right link 3 about its centre of mass (z), &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="1e-6" max="50" start="0.011053"/>
    </ScalarVariable>
    <ScalarVariable name="limits.position" valueReference="98" description="Enforce the joint position limits limits.q_min/q_max with a stiff, damped stop (off: no stop)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="limits.velocity" valueReference="99" description="Brake joints faster than limits.qd_max (off: no speed limit)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="limits.q_min[1]" valueReference="100" description="Lower position limit of s0 (both arms; URDF)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="-6.283185307179586" max="6.283185307179586" start="-1.70168"/>
    </ScalarVariable>
    <ScalarVariable name="limits.q_min[2]" valueReference="101" description="Lower position limit of e1 (both arms; URDF)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="-6.283185307179586" max="6.283185307179586" start="-0.05"/>
    </ScalarVariable>
    <ScalarVariable name="limits.q_min[3]" valueReference="102" description="Lower position limit of w1 (both arms; URDF)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="-6.283185307179586" max="6.283185307179586" start="-1.5708"/>
    </ScalarVariable>
    <ScalarVariable name="limits.q_max[1]" valueReference="103" description="Upper position limit of s0 (both arms; URDF), &gt; limits.q_min[1]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="-6.283185307179586" max="6.283185307179586" start="1.70168"/>
    </ScalarVariable>
    <ScalarVariable name="limits.q_max[2]" valueReference="104" description="Upper position limit of e1 (both arms; URDF), &gt; limits.q_min[2]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="-6.283185307179586" max="6.283185307179586" start="2.618"/>
    </ScalarVariable>
    <ScalarVariable name="limits.q_max[3]" valueReference="105" description="Upper position limit of w1 (both arms; URDF), &gt; limits.q_min[3]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="-6.283185307179586" max="6.283185307179586" start="2.094"/>
    </ScalarVariable>
    <ScalarVariable name="limits.qd_max[1]" valueReference="106" description="Speed limit of s0 (both arms; URDF), &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.001" max="100" start="1.5"/>
    </ScalarVariable>
    <ScalarVariable name="limits.qd_max[2]" valueReference="107" description="Speed limit of e1 (both arms; URDF), &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.001" max="100" start="1.5"/>
    </ScalarVariable>
    <ScalarVariable name="limits.qd_max[3]" valueReference="108" description="Speed limit of w1 (both arms; URDF), &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.001" max="100" start="4"/>
    </ScalarVariable>
    <ScalarVariable name="limits.stiffness" valueReference="109" description="Stiffness of the position stops, &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="1" max="1000000" start="10000"/>
    </ScalarVariable>
    <ScalarVariable name="limits.damping" valueReference="110" description="Damping of the position stops while in contact" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0" max="1000" start="20"/>
    </ScalarVariable>
    <ScalarVariable name="limits.velocity_damping" valueReference="111" description="Braking torque per rad/s of speed above limits.qd_max, &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.001" max="1000" start="100"/>
    </ScalarVariable>
    <ScalarVariable name="grasp.released" valueReference="112" description="The grippers have let go: no grasp wrench, the object moves on by itself (off: held)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies=""/>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies=""/>
      <Unknown index="19" dependencies=""/>
      <Unknown index="20" dependencies=""/>
      <Unknown index="21" dependencies=""/>
      <Unknown index="22" dependencies=""/>
      <Unknown index="23" dependencies=""/>
      <Unknown index="24" dependencies=""/>
      <Unknown index="25" dependencies=""/>
      <Unknown index="26" dependencies=""/>
      <Unknown index="27" dependencies=""/>
      <Unknown index="28" dependencies=""/>
      <Unknown index="29" dependencies=""/>
      <Unknown index="30" dependencies=""/>
      <Unknown index="31" dependencies="1"/>
      <Unknown index="32" dependencies="2"/>
      <Unknown index="33" dependencies="3"/>
      <Unknown index="34" dependencies="4"/>
      <Unknown index="35" dependencies="5"/>
      <Unknown index="36" dependencies="6"/>
      <Unknown index="37" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies=""/>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies=""/>
      <Unknown index="19" dependencies=""/>
      <Unknown index="20" dependencies=""/>
      <Unknown index="21" dependencies=""/>
      <Unknown index="22" dependencies=""/>
      <Unknown index="23" dependencies=""/>
      <Unknown index="24" dependencies=""/>
      <Unknown index="25" dependencies=""/>
      <Unknown index="26" dependencies=""/>
      <Unknown index="27" dependencies=""/>
      <Unknown index="28" dependencies=""/>
      <Unknown index="29" dependencies=""/>
      <Unknown index="30" dependencies=""/>
      <Unknown index="31" dependencies="1"/>
      <Unknown index="32" dependencies="2"/>
      <Unknown index="33" dependencies="3"/>
      <Unknown index="34" dependencies="4"/>
      <Unknown index="35" dependencies="5"/>
      <Unknown index="36" dependencies="6"/>
      <Unknown index="37" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
