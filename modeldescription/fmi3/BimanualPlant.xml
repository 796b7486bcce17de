<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="BimanualPlant" instantiationToken="{42929079-a478-5fa7-7c4d-2ea6f93775b4}" description="Two planar Baxter arms (s0, e1, w1) holding one object through a compliant grasp, with joint friction and torque limits" author="The GANN bimanual FMU authors" version="0.1.0" copyright="Copyright (c) 2026 The GANN bimanual FMU authors" license="MIT" generationTool="fmi2-rs 0.1.0" variableNamingConvention="structured">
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
    <Float64 name="time" valueReference="113" description="Simulation time (the FMI 3.0 independent variable; not readable by fmi3GetFloat64)" causality="independent" variability="continuous" unit="s"/>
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
    <Float64 name="object.x0" valueReference="37" description="Initial object position x; joints start at its inverse kinematics" causality="parameter" variability="fixed" initial="exact" unit="m" min="-2" max="2" start="0.55"/>
    <Float64 name="object.y0" valueReference="38" description="Initial object position y" causality="parameter" variability="fixed" initial="exact" unit="m" min="-2" max="2" start="0.2"/>
    <Float64 name="object.theta0" valueReference="39" description="Initial object heading" causality="parameter" variability="fixed" initial="exact" unit="rad" min="-3.141592653589793" max="3.141592653589793" start="0.2"/>
    <Float64 name="object.mass" valueReference="40" description="Object mass (M_o of eq. (3)), &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="kg" min="0.005" max="10" start="0.1"/>
    <Float64 name="object.inertia" valueReference="41" description="Object inertia about z (M_o of eq. (3)), &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" min="2.5e-5" max="1" start="0.000106"/>
    <Float64 name="grasp.k_lin" valueReference="42" description="Grasp translational stiffness, &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="N/m" min="1" max="1000000" start="2000"/>
    <Float64 name="grasp.d_lin" valueReference="43" description="Grasp translational damping" causality="parameter" variability="fixed" initial="exact" unit="N.s/m" min="0" max="150" start="20"/>
    <Float64 name="grasp.k_rot" valueReference="44" description="Grasp rotational stiffness, &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="N.m/rad" min="0.001" max="10000" start="5"/>
    <Float64 name="grasp.d_rot" valueReference="45" description="Grasp rotational damping" causality="parameter" variability="fixed" initial="exact" unit="N.m.s/rad" min="0" max="0.35" start="0.05"/>
    <Float64 name="friction.viscous" valueReference="46" description="Viscous friction b of s0/e1/w1 (both arms)" causality="parameter" variability="fixed" initial="exact" unit="N.m.s/rad" min="0" max="100" start="0.7 0.7 0.7">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="friction.coulomb" valueReference="49" description="Coulomb friction tau_c of s0/e1/w1: tau_c tanh(qd/v_coulomb)" causality="parameter" variability="fixed" initial="exact" unit="N.m" min="0" max="100" start="1 1 0.3">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="friction.v_coulomb" valueReference="52" description="Velocity scale of the smoothed Coulomb friction, &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="rad/s" min="0.0001" max="10" start="0.01"/>
    <Float64 name="tau_max" valueReference="53" description="Torque limit of s0/e1/w1 (both arms), &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="N.m" min="0.001" max="1000" start="50 50 15">
      <Dimension start="3"/>
    </Float64>
    <Boolean name="encoder.quantize" valueReference="56" description="Quantize the measured joint angles to the encoder resolution" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Int32 name="encoder.bits" valueReference="57" description="Encoder resolution in bits per turn (Baxter: 14)" causality="parameter" variability="fixed" initial="exact" min="1" max="31" start="14"/>
    <Float64 name="h_internal" valueReference="58" description="Longest internal RK4 step; each communication step is split into equal substeps" causality="parameter" variability="fixed" initial="exact" unit="s" min="1e-6" max="0.001" start="0.00025"/>
    <Float64 name="object.vx0" valueReference="59" description="Initial object velocity along x; the arms start moving with it (dq/dt = J_i^-1 dx/dt)" causality="parameter" variability="fixed" initial="exact" unit="m/s" min="-10" max="10" start="0"/>
    <Float64 name="object.vy0" valueReference="60" description="Initial object velocity along y" causality="parameter" variability="fixed" initial="exact" unit="m/s" min="-10" max="10" start="0"/>
    <Float64 name="object.omega0" valueReference="61" description="Initial object angular velocity about z" causality="parameter" variability="fixed" initial="exact" unit="rad/s" min="-20" max="20" start="0"/>
    <Float64 name="left.link1.length" valueReference="62" description="Link vector of left link 1 (s0 to e1), component along the link heading, &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="m" min="0.001" max="2" start="0.43342"/>
    <Float64 name="left.link1.offset" valueReference="63" description="Link vector of left link 1, lateral component (to the left of the heading)" causality="parameter" variability="fixed" initial="exact" unit="m" min="-1" max="1" start="-0.069"/>
    <Float64 name="left.link1.mass" valueReference="64" description="Mass of left link 1 (in M_i of eq. (2)), &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="kg" min="0.001" max="200" start="13.24024"/>
    <Float64 name="left.link1.com_along" valueReference="65" description="Centre of mass of left link 1 from joint s0, along the heading" causality="parameter" variability="fixed" initial="exact" unit="m" min="-2" max="2" start="0.15579"/>
    <Float64 name="left.link1.com_lateral" valueReference="66" description="Centre of mass of left link 1 from joint s0, lateral" causality="parameter" variability="fixed" initial="exact" unit="m" min="-1" max="1" start="0"/>
    <Float64 name="left.link1.inertia" valueReference="67" description="Inertia of left link 1 about its centre of mass (z), &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" min="1e-6" max="50" start="0.367794"/>
    <Float64 name="left.link2.length" valueReference="68" description="Link vector of left link 2 (e1 to w1), component along the link heading, &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="m" min="0.001" max="2" start="0.37429"/>
    <Float64 name="left.link2.offset" valueReference="69" description="Link vector of left link 2, lateral component (to the left of the heading)" causality="parameter" variability="fixed" initial="exact" unit="m" min="-1" max="1" start="-0.01"/>
    <Float64 name="left.link2.mass" valueReference="70" description="Mass of left link 2 (in M_i of eq. (2)), &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="kg" min="0.001" max="200" start="4.31891"/>
    <Float64 name="left.link2.com_along" valueReference="71" description="Centre of mass of left link 2 from joint e1, along the heading" causality="parameter" variability="fixed" initial="exact" unit="m" min="-2" max="2" start="0.139"/>
    <Float64 name="left.link2.com_lateral" valueReference="72" description="Centre of mass of left link 2 from joint e1, lateral" causality="parameter" variability="fixed" initial="exact" unit="m" min="-1" max="1" start="0"/>
    <Float64 name="left.link2.inertia" valueReference="73" description="Inertia of left link 2 about its centre of mass (z), &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" min="1e-6" max="50" start="0.076794"/>
    <Float64 name="left.link3.length" valueReference="74" description="Link vector of left link 3 (w1 to the grasp point), component along the link heading, &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="m" min="0.001" max="2" start="0.254525"/>
    <Float64 name="left.link3.offset" valueReference="75" description="Link vector of left link 3, lateral component (to the left of the heading)" causality="parameter" variability="fixed" initial="exact" unit="m" min="-1" max="1" start="0"/>
    <Float64 name="left.link3.mass" valueReference="76" description="Mass of left link 3 (in M_i of eq. (2)), &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="kg" min="0.001" max="200" start="2.15237"/>
    <Float64 name="left.link3.com_along" valueReference="77" description="Centre of mass of left link 3 from joint w1, along the heading" causality="parameter" variability="fixed" initial="exact" unit="m" min="-2" max="2" start="0.08619"/>
    <Float64 name="left.link3.com_lateral" valueReference="78" description="Centre of mass of left link 3 from joint w1, lateral" causality="parameter" variability="fixed" initial="exact" unit="m" min="-1" max="1" start="-0.00651"/>
    <Float64 name="left.link3.inertia" valueReference="79" description="Inertia of left link 3 about its centre of mass (z), &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" min="1e-6" max="50" start="0.011053"/>
    <Float64 name="right.link1.length" valueReference="80" description="Link vector of right link 1 (s0 to e1), component along the link heading, &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="m" min="0.001" max="2" start="0.43342"/>
    <Float64 name="right.link1.offset" valueReference="81" description="Link vector of right link 1, lateral component (to the left of the heading)" causality="parameter" variability="fixed" initial="exact" unit="m" min="-1" max="1" start="0.069"/>
    <Float64 name="right.link1.mass" valueReference="82" description="Mass of right link 1 (in M_i of eq. (2)), &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="kg" min="0.001" max="200" start="13.24024"/>
    <Float64 name="right.link1.com_along" valueReference="83" description="Centre of mass of right link 1 from joint s0, along the heading" causality="parameter" variability="fixed" initial="exact" unit="m" min="-2" max="2" start="0.15579"/>
    <Float64 name="right.link1.com_lateral" valueReference="84" description="Centre of mass of right link 1 from joint s0, lateral" causality="parameter" variability="fixed" initial="exact" unit="m" min="-1" max="1" start="0"/>
    <Float64 name="right.link1.inertia" valueReference="85" description="Inertia of right link 1 about its centre of mass (z), &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" min="1e-6" max="50" start="0.367794"/>
    <Float64 name="right.link2.length" valueReference="86" description="Link vector of right link 2 (e1 to w1), component along the link heading, &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="m" min="0.001" max="2" start="0.37429"/>
    <Float64 name="right.link2.offset" valueReference="87" description="Link vector of right link 2, lateral component (to the left of the heading)" causality="parameter" variability="fixed" initial="exact" unit="m" min="-1" max="1" start="0.01"/>
    <Float64 name="right.link2.mass" valueReference="88" description="Mass of right link 2 (in M_i of eq. (2)), &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="kg" min="0.001" max="200" start="4.31891"/>
    <Float64 name="right.link2.com_along" valueReference="89" description="Centre of mass of right link 2 from joint e1, along the heading" causality="parameter" variability="fixed" initial="exact" unit="m" min="-2" max="2" start="0.139"/>
    <Float64 name="right.link2.com_lateral" valueReference="90" description="Centre of mass of right link 2 from joint e1, lateral" causality="parameter" variability="fixed" initial="exact" unit="m" min="-1" max="1" start="0"/>
    <Float64 name="right.link2.inertia" valueReference="91" description="Inertia of right link 2 about its centre of mass (z), &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" min="1e-6" max="50" start="0.076794"/>
    <Float64 name="right.link3.length" valueReference="92" description="Link vector of right link 3 (w1 to the grasp point), component along the link heading, &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="m" min="0.001" max="2" start="0.254525"/>
    <Float64 name="right.link3.offset" valueReference="93" description="Link vector of right link 3, lateral component (to the left of the heading)" causality="parameter" variability="fixed" initial="exact" unit="m" min="-1" max="1" start="0"/>
    <Float64 name="right.link3.mass" valueReference="94" description="Mass of right link 3 (in M_i of eq. (2)), &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="kg" min="0.001" max="200" start="2.15237"/>
    <Float64 name="right.link3.com_along" valueReference="95" description="Centre of mass of right link 3 from joint w1, along the heading" causality="parameter" variability="fixed" initial="exact" unit="m" min="-2" max="2" start="0.08619"/>
    <Float64 name="right.link3.com_lateral" valueReference="96" description="Centre of mass of right link 3 from joint w1, lateral" causality="parameter" variability="fixed" initial="exact" unit="m" min="-1" max="1" start="0.00651"/>
    <Float64 name="right.link3.inertia" valueReference="97" description="Inertia of right link 3 about its centre of mass (z), &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" min="1e-6" max="50" start="0.011053"/>
    <Boolean name="limits.position" valueReference="98" description="Enforce the joint position limits limits.q_min/q_max with a stiff, damped stop (off: no stop)" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Boolean name="limits.velocity" valueReference="99" description="Brake joints faster than limits.qd_max (off: no speed limit)" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Float64 name="limits.q_min" valueReference="100" description="Lower position limit of s0/e1/w1 (both arms; URDF)" causality="parameter" variability="fixed" initial="exact" unit="rad" min="-6.283185307179586" max="6.283185307179586" start="-1.70168 -0.05 -1.5708">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="limits.q_max" valueReference="103" description="Upper position limit of s0/e1/w1 (both arms; URDF), &gt; limits.q_min[k]" causality="parameter" variability="fixed" initial="exact" unit="rad" min="-6.283185307179586" max="6.283185307179586" start="1.70168 2.618 2.094">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="limits.qd_max" valueReference="106" description="Speed limit of s0/e1/w1 (both arms; URDF), &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="rad/s" min="0.001" max="100" start="1.5 1.5 4">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="limits.stiffness" valueReference="109" description="Stiffness of the position stops, &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="N.m/rad" min="1" max="1000000" start="10000"/>
    <Float64 name="limits.damping" valueReference="110" description="Damping of the position stops while in contact" causality="parameter" variability="fixed" initial="exact" unit="N.m.s/rad" min="0" max="1000" start="20"/>
    <Float64 name="limits.velocity_damping" valueReference="111" description="Braking torque per rad/s of speed above limits.qd_max, &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="N.m.s/rad" min="0.001" max="1000" start="100"/>
    <Boolean name="grasp.released" valueReference="112" description="The grippers have let go: no grasp wrench, the object moves on by itself (off: held)" causality="parameter" variability="fixed" initial="exact" start="false"/>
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
