<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="GannController" instantiationToken="{2affa4b1-aeda-b687-4227-cccea7573166}" description="Global adaptive neural-network (GANN) controller of two planar Baxter arms holding one object, with prescribed-performance funnel (Yang et al., IEEE TII 2017); a sampled controller" author="The GANN bimanual FMU authors" version="0.1.0" copyright="Copyright (c) 2026 The GANN bimanual FMU authors" license="MIT" generationTool="fmi2-rs 0.1.0" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="GannController" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="rad/s"><BaseUnit s="-1" rad="1"/></Unit>
    <Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
    <Unit name="rad/s2"><BaseUnit s="-2" rad="1"/></Unit>
    <Unit name="1/s"><BaseUnit s="-1"/></Unit>
    <Unit name="1/s2"><BaseUnit s="-2"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="N.m"><BaseUnit kg="1" m="2" s="-2"/></Unit>
    <Unit name="N/s"><BaseUnit kg="1" m="1" s="-3"/></Unit>
    <Unit name="N.m/s"><BaseUnit kg="1" m="2" s="-3"/></Unit>
    <Unit name="N.m.s/rad"><BaseUnit kg="1" m="2" s="-1" rad="-1"/></Unit>
    <Unit name="N.m.s2/rad"><BaseUnit kg="1" m="2" rad="-1"/></Unit>
    <Unit name="N.m.s2/rad2"><BaseUnit kg="1" m="2" rad="-2"/></Unit>
    <Unit name="N.m.rad/s"><BaseUnit kg="1" m="2" s="-3" rad="1"/></Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <EnumerationType name="Mode">
      <Item name="gann" value="0" description="GANN eqs. (32)-(34)"/>
      <Item name="u1" value="1" description="no NN, no robust term, no adaptation"/>
      <Item name="u2" value="2" description="u1 and P = 0, sigma = 0"/>
    </EnumerationType>
    <EnumerationType name="Profile">
      <Item name="sampled" value="0" description="the sampled-data law (docs/robustness.md)"/>
      <Item name="paper" value="1" description="the paper&apos;s law eqs. (32)-(34) exactly"/>
    </EnumerationType>
    <EnumerationType name="PoseSource">
      <Item name="kinematics" value="0" description="rigid-grasp kinematics eq. (1)"/>
      <Item name="measured" value="1" description="the inputs object.x, object.y, object.theta"/>
    </EnumerationType>
    <EnumerationType name="Tracking">
      <Item name="shared" value="0" description="the shared error e = xhat - x_d of the paper"/>
      <Item name="per_arm" value="1" description="each arm&apos;s own error e_i = p_i(q_i) - x_d -+ delta_0/2"/>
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
    <Float64 name="time" valueReference="188" description="Simulation time (the FMI 3.0 independent variable; not readable by fmi3GetFloat64)" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="left.q" valueReference="0" description="Measured angle of the left s0/e1/w1, a component of q_1 (arm 1 of the paper), sampled at the communication point" causality="input" variability="continuous" unit="rad" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="left.qd" valueReference="3" description="Measured velocity of the left s0/e1/w1, a component of dq_1/dt, sampled at the communication point" causality="input" variability="continuous" unit="rad/s" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="right.q" valueReference="6" description="Measured angle of the right s0/e1/w1, a component of q_2 (arm 2 of the paper), sampled at the communication point" causality="input" variability="continuous" unit="rad" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="right.qd" valueReference="9" description="Measured velocity of the right s0/e1/w1, a component of dq_2/dt, sampled at the communication point" causality="input" variability="continuous" unit="rad/s" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="xd" valueReference="12" description="Desired object pose x_d, eq. (45), x/y/theta (m, m, rad)" causality="input" variability="continuous" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="xd_dot" valueReference="15" description="Desired object velocity dx_d/dt (analytic), x/y/theta (m/s, m/s, rad/s)" causality="input" variability="continuous" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="xd_ddot" valueReference="18" description="Desired object acceleration d2x_d/dt2 (analytic), x/y/theta (m/s2, m/s2, rad/s2)" causality="input" variability="continuous" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="left.tau" valueReference="21" description="Joint torque tau_1 of the control law eq. (32), left s0/e1/w1, saturated to +-tau_max; computed from the inputs at t, held over [t, t+h)" causality="output" variability="continuous" initial="calculated" unit="N.m">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="right.tau" valueReference="24" description="Joint torque tau_2 of the control law eq. (32), right s0/e1/w1, saturated to +-tau_max; computed from the inputs at t, held over [t, t+h)" causality="output" variability="continuous" initial="calculated" unit="N.m">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="e" valueReference="27" description="Tracking error e = xhat - x_d, eq. (8), x/y/theta (m, m, rad)" causality="output" variability="continuous" initial="calculated">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="bound_lower" valueReference="30" description="Lower funnel bound phi_a = -beta1 phi, eq. (9), x/y/theta (m, m, rad)" causality="output" variability="continuous" initial="calculated">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="bound_upper" valueReference="33" description="Upper funnel bound phi_b = beta2 phi, eq. (9), x/y/theta (m, m, rad)" causality="output" variability="continuous" initial="calculated">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="xi" valueReference="36" description="Transformed error xi, eqs. (10)-(11), x/y/theta: e/phi_b if e &gt;= 0 else e/phi_a; &gt;= 1 outside the funnel (reported unclamped)" causality="output" variability="continuous" initial="calculated" min="0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="xhat" valueReference="39" description="Object pose estimate xhat = (p_1(q_1) + p_2(q_2))/2 from the rigid-grasp kinematics eq. (1), x/y/theta (m, m, rad)" causality="output" variability="continuous" initial="calculated">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="left.switch_weight" valueReference="42" description="Switching weight M_1 of eq. (30) (Q_1 = M_1 I): 1 inside the NN region, 0 outside, left arm" causality="output" variability="continuous" initial="calculated" min="0" max="1"/>
    <Float64 name="left.weight_norm" valueReference="43" description="Norm of the NN weight column ||W_1,j|| of eq. (34) for joint s0/e1/w1 of the left arm, after the step&apos;s update" causality="output" variability="continuous" initial="calculated" unit="N.m" min="0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="right.switch_weight" valueReference="46" description="Switching weight M_2 of eq. (30) (Q_2 = M_2 I): 1 inside the NN region, 0 outside, right arm" causality="output" variability="continuous" initial="calculated" min="0" max="1"/>
    <Float64 name="right.weight_norm" valueReference="47" description="Norm of the NN weight column ||W_2,j|| of eq. (34) for joint s0/e1/w1 of the right arm, after the step&apos;s update" causality="output" variability="continuous" initial="calculated" unit="N.m" min="0">
      <Dimension start="3"/>
    </Float64>
    <Boolean name="outside_funnel" valueReference="50" description="Some xi_k &gt;= 1: the error is outside the funnel (P of eq. (15) uses xi clamped to xi_max; one warning per exit)" causality="output" variability="discrete" initial="calculated"/>
    <Boolean name="left.saturated" valueReference="51" description="Some torque of the left arm exceeded tau_max and was clipped" causality="output" variability="discrete" initial="calculated"/>
    <Boolean name="left.outside_nn_domain" valueReference="52" description="M_1 &lt; 1: Z_1 = (q, dq/dt, alpha, dalpha/dt) left the NN active region, the robust term Phi^b of eq. (33) takes part" causality="output" variability="discrete" initial="calculated"/>
    <Boolean name="left.near_singular" valueReference="53" description="J_1 is ill conditioned: J_1^+ of eq. (19) is the truncated SVD pseudo-inverse instead of the inverse" causality="output" variability="discrete" initial="calculated"/>
    <Boolean name="right.saturated" valueReference="54" description="Some torque of the right arm exceeded tau_max and was clipped" causality="output" variability="discrete" initial="calculated"/>
    <Boolean name="right.outside_nn_domain" valueReference="55" description="M_2 &lt; 1: Z_2 = (q, dq/dt, alpha, dalpha/dt) left the NN active region, the robust term Phi^b of eq. (33) takes part" causality="output" variability="discrete" initial="calculated"/>
    <Boolean name="right.near_singular" valueReference="56" description="J_2 is ill conditioned: J_2^+ of eq. (19) is the truncated SVD pseudo-inverse instead of the inverse" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="object.x" valueReference="57" description="Measured object position x (connect the plant&apos;s object.x); used when pose.source is 1" causality="input" variability="continuous" unit="m" start="0"/>
    <Float64 name="object.y" valueReference="58" description="Measured object position y (connect the plant&apos;s object.y); used when pose.source is 1" causality="input" variability="continuous" unit="m" start="0"/>
    <Float64 name="object.theta" valueReference="59" description="Measured object heading theta (connect the plant&apos;s object.theta); used when pose.source is 1" causality="input" variability="continuous" unit="rad" start="0"/>
    <Float64 name="funnel.relaxation" valueReference="60" description="Widening r of the funnel half-width over eq. (9), x/y/theta: the bounds are -beta1 (phi + r), beta2 (phi + r); r &gt; 0 after torques saturated (profile 0; 0 in profile 1)" causality="output" variability="continuous" initial="calculated" min="0">
      <Dimension start="3"/>
    </Float64>
    <Boolean name="funnel.relaxing" valueReference="63" description="A torque saturated at this step, so the funnel clock stands still over it (profile 0; never in profile 1)" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="left.f" valueReference="64" description="Measured grasp wrench of the left arm, x/y/moment (pose-conjugate: force at the object origin, moment about z): F_oe,1 of a wrist sensor, or the plant&apos;s internal force f_1; used only when force.feedback is true; while all six of left.f, right.f are 0 the loop holds its state (no measurement)" causality="input" variability="continuous" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="right.f" valueReference="67" description="Measured grasp wrench of the right arm, x/y/moment (pose-conjugate: force at the object origin, moment about z): F_oe,2 of a wrist sensor, or the plant&apos;s internal force f_2; used only when force.feedback is true; while all six of left.f, right.f are 0 the loop holds its state (no measurement)" causality="input" variability="continuous" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="force.correction" valueReference="70" description="Internal-force loop correction u, x/y/moment: the left arm adds -J_1^T u, the right arm +J_2^T u to eq. (32) (0 when force.feedback is false)" causality="output" variability="continuous" initial="calculated">
      <Dimension start="3"/>
    </Float64>
    <Boolean name="force.active" valueReference="73" description="The internal-force loop runs on a measurement: force.feedback is true, profile is 0 and left.f, right.f are not all at their start value 0" causality="output" variability="discrete" initial="calculated"/>
    <Enumeration name="mode" valueReference="74" description="Controller: 0 = GANN eqs. (32)-(34); 1 = u1 (no NN, no robust term, no adaptation); 2 = u2 (u1 and P = 0, sigma = 0); paper Fig. 7" causality="parameter" variability="fixed" initial="exact" declaredType="Mode" min="0" max="2" start="0"/>
    <Float64 name="K1" valueReference="75" description="K_1 diagonal, eq. (19), x/y/theta" causality="parameter" variability="fixed" initial="exact" unit="1/s" min="0.01" max="1000" start="10 9 9">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="left.K2" valueReference="78" description="K_21 diagonal, eq. (32), left s0/e1/w1" causality="parameter" variability="fixed" initial="exact" unit="N.m.s/rad" min="0.01" max="10000" start="9 4.5 1.2">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="right.K2" valueReference="81" description="K_22 diagonal, eq. (32), right s0/e1/w1" causality="parameter" variability="fixed" initial="exact" unit="N.m.s/rad" min="0.01" max="10000" start="9 4.5 1.2">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="rho0" valueReference="84" description="rho_0 of the performance function phi, eq. (9), x/y/theta (m, m, rad)" causality="parameter" variability="fixed" initial="exact" min="0.0001" max="10" start="0.2 0.2 0.4">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="rho_inf" valueReference="87" description="rho_inf of eq. (9), x/y/theta (0 &lt; rho_inf &lt; rho0; m, m, rad)" causality="parameter" variability="fixed" initial="exact" min="1e-5" max="1" start="0.012 0.012 0.025">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="a" valueReference="90" description="Convergence rate a of eq. (9), x/y/theta" causality="parameter" variability="fixed" initial="exact" unit="1/s" min="0.001" max="100" start="2.5 2.5 2.5">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="beta1" valueReference="93" description="beta_1 of phi_a = -beta_1 phi, eq. (9), x/y/theta" causality="parameter" variability="fixed" initial="exact" min="0.01" max="100" start="1 1 1">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="beta2" valueReference="96" description="beta_2 of phi_b = beta_2 phi, eq. (9), x/y/theta" causality="parameter" variability="fixed" initial="exact" min="0.01" max="100" start="1 1 1">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="k_a" valueReference="99" description="k_a of sigma_k = sqrt((dphi_a/phi_a)^2 + (dphi_b/phi_b)^2 + k_a), eq. (19)" causality="parameter" variability="fixed" initial="exact" unit="1/s2" min="1e-6" max="10000" start="0.1"/>
    <Float64 name="left.Theta" valueReference="100" description="Adaptation gain Theta_1 (Theta_1 = diag(Theta), scalar) of eq. (34), left arm" causality="parameter" variability="fixed" initial="exact" min="1e-6" max="10000" start="2"/>
    <Float64 name="left.gamma" valueReference="101" description="Leakage gamma_1 of the adaptation law eq. (34), left arm" causality="parameter" variability="fixed" initial="exact" min="1e-6" max="1000" start="0.01"/>
    <Float64 name="right.Theta" valueReference="102" description="Adaptation gain Theta_2 (Theta_2 = diag(Theta), scalar) of eq. (34), right arm" causality="parameter" variability="fixed" initial="exact" min="1e-6" max="10000" start="2"/>
    <Float64 name="right.gamma" valueReference="103" description="Leakage gamma_2 of the adaptation law eq. (34), right arm" causality="parameter" variability="fixed" initial="exact" min="1e-6" max="1000" start="0.01"/>
    <Float64 name="varpi" valueReference="104" description="varpi of the robust term Phi^b = f^U tanh(f^U z / varpi), eq. (33)" causality="parameter" variability="fixed" initial="exact" unit="N.m.rad/s" min="1e-6" max="1000" start="0.1"/>
    <Float64 name="left.fd" valueReference="105" description="Desired internal force f_d1 of eq. (32), x/y/theta (object coordinates; N, N, N.m)" causality="parameter" variability="fixed" initial="exact" min="-1000" max="1000" start="0 3 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="right.fd" valueReference="108" description="Desired internal force f_d2 of eq. (32), x/y/theta (object coordinates; N, N, N.m)" causality="parameter" variability="fixed" initial="exact" min="-1000" max="1000" start="0 -3 0">
      <Dimension start="3"/>
    </Float64>
    <Int32 name="nn.centres" valueReference="111" description="RBF centres per input dimension, eqs. (23)-(24): n^6 + n^9 nodes per arm (20412 for n = 3)" causality="parameter" variability="fixed" initial="exact" min="2" max="4" start="3"/>
    <Float64 name="nn.q_min" valueReference="112" description="Lower end of the NN range (first centre) of the joint angle s0/e1/w1, both arms" causality="parameter" variability="fixed" initial="exact" unit="rad" min="-6.283185307179586" max="6.283185307179586" start="-1.7 -1.05 -1.57">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="nn.q_max" valueReference="115" description="Upper end of the NN range (last centre) of the joint angle s0/e1/w1, both arms" causality="parameter" variability="fixed" initial="exact" unit="rad" min="-6.283185307179586" max="6.283185307179586" start="1.7 2.61 2.09">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="nn.v_max" valueReference="118" description="NN range [-v_max, v_max] of every velocity-like input (dq/dt, alpha, dalpha/dt)" causality="parameter" variability="fixed" initial="exact" unit="rad/s" min="0.01" max="100" start="1.5"/>
    <Float64 name="nn.width_scale" valueReference="119" description="Gaussian width vartheta of eq. (24) = centre spacing x width_scale" causality="parameter" variability="fixed" initial="exact" min="0.1" max="10" start="1"/>
    <Float64 name="switch.d1_scale" valueReference="120" description="d_1 of eq. (31) = d1_scale x half-width of each input&apos;s NN range (&lt; d2_scale)" causality="parameter" variability="fixed" initial="exact" min="0.01" max="100" start="1"/>
    <Float64 name="switch.d2_scale" valueReference="121" description="d_2 of eq. (31) = d2_scale x half-width of each input&apos;s NN range" causality="parameter" variability="fixed" initial="exact" min="0.01" max="100" start="1.5"/>
    <Float64 name="switch.omega" valueReference="122" description="omega of eq. (31) (&gt;= 1)" causality="parameter" variability="fixed" initial="exact" min="1" max="100" start="1"/>
    <Float64 name="fU.c0" valueReference="123" description="c0 (&gt; 0) of the known bound f^U_j = c0_j + c1_j ||dalpha/dt|| + c2_j ||dq/dt|| ||alpha|| of eq. (33), joint s0/e1/w1" causality="parameter" variability="fixed" initial="exact" unit="N.m" min="0.001" max="1000" start="2 2 2">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="fU.c1" valueReference="126" description="c1 (&gt;= 0) of the known bound f^U_j = c0_j + c1_j ||dalpha/dt|| + c2_j ||dq/dt|| ||alpha|| of eq. (33), joint s0/e1/w1" causality="parameter" variability="fixed" initial="exact" unit="N.m.s2/rad" min="0" max="1000" start="1 1 1">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="fU.c2" valueReference="129" description="c2 (&gt;= 0) of the known bound f^U_j = c0_j + c1_j ||dalpha/dt|| + c2_j ||dq/dt|| ||alpha|| of eq. (33), joint s0/e1/w1" causality="parameter" variability="fixed" initial="exact" unit="N.m.s2/rad2" min="0" max="1000" start="1 1 1">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="tau_max" valueReference="132" description="Joint torque limit of s0/e1/w1 (both arms): the torque of eq. (32) is saturated to +-tau_max" causality="parameter" variability="fixed" initial="exact" unit="N.m" min="0.001" max="1000" start="50 50 15">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="xi_max" valueReference="135" description="Largest xi used in eq. (15) (0 &lt; xi_max &lt; 1): outside the funnel xi is clamped to it" causality="parameter" variability="fixed" initial="exact" min="0.001" max="0.999999" start="0.999"/>
    <Float64 name="kin.left.base" valueReference="136" description="Position of the left s0 axis in the base frame, x/y (controller&apos;s kinematics p_1(q), eq. (1))" causality="parameter" variability="fixed" initial="exact" unit="m" min="-2" max="2" start="0.064027 0.259027">
      <Dimension start="2"/>
    </Float64>
    <Float64 name="kin.left.heading_offset" valueReference="138" description="Heading psi_0 of the left link 1 at s0 = 0" causality="parameter" variability="fixed" initial="exact" unit="rad" min="-6.283185307179586" max="6.283185307179586" start="0.7853981633974483"/>
    <Float64 name="kin.left.link1" valueReference="139" description="left link 1 vector to the e1 axis in the link&apos;s frame, along/lateral" causality="parameter" variability="fixed" initial="exact" unit="m" min="-2" max="2" start="0.43342 -0.069">
      <Dimension start="2"/>
    </Float64>
    <Float64 name="kin.left.link2" valueReference="141" description="left link 2 vector to the w1 axis in the link&apos;s frame, along/lateral" causality="parameter" variability="fixed" initial="exact" unit="m" min="-2" max="2" start="0.37429 -0.01">
      <Dimension start="2"/>
    </Float64>
    <Float64 name="kin.left.link3" valueReference="143" description="left link 3 vector to the grasp point in the link&apos;s frame, along/lateral" causality="parameter" variability="fixed" initial="exact" unit="m" min="-2" max="2" start="0.254525 0">
      <Dimension start="2"/>
    </Float64>
    <Float64 name="kin.left.grasp" valueReference="145" description="left grasp point in the object frame, x/y" causality="parameter" variability="fixed" initial="exact" unit="m" min="-1" max="1" start="0 0.05">
      <Dimension start="2"/>
    </Float64>
    <Float64 name="kin.left.grip_heading" valueReference="147" description="left gripper heading minus object heading" causality="parameter" variability="fixed" initial="exact" unit="rad" min="-6.283185307179586" max="6.283185307179586" start="-1.5707963267948966"/>
    <Float64 name="kin.right.base" valueReference="148" description="Position of the right s0 axis in the base frame, x/y (controller&apos;s kinematics p_2(q), eq. (1))" causality="parameter" variability="fixed" initial="exact" unit="m" min="-2" max="2" start="0.064027 -0.259027">
      <Dimension start="2"/>
    </Float64>
    <Float64 name="kin.right.heading_offset" valueReference="150" description="Heading psi_0 of the right link 1 at s0 = 0" causality="parameter" variability="fixed" initial="exact" unit="rad" min="-6.283185307179586" max="6.283185307179586" start="-0.7853981633974483"/>
    <Float64 name="kin.right.link1" valueReference="151" description="right link 1 vector to the e1 axis in the link&apos;s frame, along/lateral" causality="parameter" variability="fixed" initial="exact" unit="m" min="-2" max="2" start="0.43342 0.069">
      <Dimension start="2"/>
    </Float64>
    <Float64 name="kin.right.link2" valueReference="153" description="right link 2 vector to the w1 axis in the link&apos;s frame, along/lateral" causality="parameter" variability="fixed" initial="exact" unit="m" min="-2" max="2" start="0.37429 0.01">
      <Dimension start="2"/>
    </Float64>
    <Float64 name="kin.right.link3" valueReference="155" description="right link 3 vector to the grasp point in the link&apos;s frame, along/lateral" causality="parameter" variability="fixed" initial="exact" unit="m" min="-2" max="2" start="0.254525 0">
      <Dimension start="2"/>
    </Float64>
    <Float64 name="kin.right.grasp" valueReference="157" description="right grasp point in the object frame, x/y" causality="parameter" variability="fixed" initial="exact" unit="m" min="-1" max="1" start="0 -0.05">
      <Dimension start="2"/>
    </Float64>
    <Float64 name="kin.right.grip_heading" valueReference="159" description="right gripper heading minus object heading" causality="parameter" variability="fixed" initial="exact" unit="rad" min="-6.283185307179586" max="6.283185307179586" start="1.5707963267948966"/>
    <Enumeration name="profile" valueReference="160" description="Control law: 0 = sampled-data law (robust-term slope limited by the step, saturation-aware funnel; docs/robustness.md); 1 = the paper&apos;s law eqs. (32)-(34) exactly" causality="parameter" variability="fixed" initial="exact" declaredType="Profile" min="0" max="1" start="0"/>
    <Enumeration name="pose.source" valueReference="161" description="Object pose: 0 = rigid-grasp kinematics eq. (1); 1 = measured (inputs object.x, object.y, object.theta): e, xi, outside_funnel report x_m - x_d; in profile 0 the law runs on the kinematics plus the low-passed gap to the measurement with the relative-motion term of the two grippers (docs/model.md section 8)" causality="parameter" variability="fixed" initial="exact" declaredType="PoseSource" min="0" max="1" start="0"/>
    <Float64 name="pose.fusion_time" valueReference="162" description="Time constant T_f of the low-pass (two stages of T_f / 2) of the gap between measured and kinematic pose (pose.source = 1, profile 0)" causality="parameter" variability="fixed" initial="exact" unit="s" min="0.0001" max="100" start="1"/>
    <Float64 name="sampled.slope_margin" valueReference="163" description="g in (0, 1]: in profile 0 the slope of the robust term of eq. (33) on joint j is at most g m_jj(q) / h" causality="parameter" variability="fixed" initial="exact" min="0.001" max="1" start="0.15"/>
    <Float64 name="sampled.barrier_step" valueReference="164" description="h_P: in profile 0 the transient control P of eq. (15) acts with the weight min(1, (h_P / h)^2) at step h (docs/robustness.md)" causality="parameter" variability="fixed" initial="exact" unit="s" min="1e-5" max="1" start="0.001"/>
    <Float64 name="sampled.adot_scale" valueReference="165" description="In profile 0 the network&apos;s alpha-dot inputs and their switching band (31) span adot_scale * nn.v_max (1: the paper&apos;s nn.v_max)" causality="parameter" variability="fixed" initial="exact" min="1" max="10" start="3"/>
    <Boolean name="force.feedback" valueReference="166" description="Internal-force loop on (profile 0; ignored in profile 1): PI law on f~ = (left.f - right.f)/2 - (f_d1 - f_d2)/2, applied in the null space of the grasp map (docs/internal_force.md)" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Float64 name="force.kp" valueReference="167" description="Proportional gain K_F,P of the internal-force loop, x/y/moment (N/N, &gt;= 0)" causality="parameter" variability="fixed" initial="exact" min="0" max="100" start="8 8 8">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="force.ki" valueReference="170" description="Integral gain K_F,I of the internal-force loop, x/y/moment (&gt;= 0)" causality="parameter" variability="fixed" initial="exact" unit="1/s" min="0" max="10000" start="160 160 160">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="force.limit" valueReference="173" description="Bound L of the integrator and of the correction u of the internal-force loop, x/y/moment (&gt; 0)" causality="parameter" variability="fixed" initial="exact" min="0.001" max="1000" start="20 20 5">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="force.kp_step" valueReference="176" description="h_FP: in profile 0 at step h the internal-force loop&apos;s proportional gain acts scaled by min(1, sqrt(h_FP / h)) (docs/robustness.md)" causality="parameter" variability="fixed" initial="exact" unit="s" min="1e-5" max="1" start="0.0005"/>
    <Float64 name="force.ki_step" valueReference="177" description="h_FI: in profile 0 at step h the internal-force loop&apos;s integral gain acts scaled by min(1, h_FI / h) (docs/robustness.md)" causality="parameter" variability="fixed" initial="exact" unit="s" min="1e-5" max="1" start="0.001"/>
    <Float64 name="force.kp_filter" valueReference="178" description="r_F: in profile 0 the internal-force loop&apos;s proportional path acts on f~ low-passed with coefficient min(1, r_F / (1 + c_P K_F,P)), the pole 1 - r_F on a rigid grasp; 0 = no filter (docs/internal_force.md)" causality="parameter" variability="fixed" initial="exact" min="0" max="1.9" start="0"/>
    <Float64 name="force.gate_time" valueReference="179" description="T_g: in profile 0 the internal-force loop&apos;s gate, at most min(M_1, M_2), rises by at most h / T_g per step and falls at once, so that the correction engages smoothly where the arms (re-)enter the NN domain; 0 = the gate is min(M_1, M_2) (docs/internal_force.md)" causality="parameter" variability="fixed" initial="exact" unit="s" min="0" max="10" start="0"/>
    <Enumeration name="tracking" valueReference="180" description="Tracking error of each arm: 0 = shared e = xhat - x_d (paper); 1 = per arm e_i = p_i(q_i) - x_d -+ delta_0/2 (docs/internal_force.md)" causality="parameter" variability="fixed" initial="exact" declaredType="Tracking" min="0" max="1" start="0"/>
    <Float64 name="tracking.offset_time" valueReference="181" description="Time constant T_delta of the internal offset delta_0 (low-pass of p_1 - p_2) removed from the per-arm errors; 0 = none (tracking = 1 only)" causality="parameter" variability="fixed" initial="exact" unit="s" min="0" max="100" start="1"/>
    <Int32 name="threads" valueReference="182" description="Cores the two arms&apos; network passes run on: 1 = one after the other; 2 = the right arm&apos;s on a persistent worker thread of this instance (bit-identical results; for a single run on an otherwise idle core, not for sweeps that fill the cores)" causality="parameter" variability="fixed" initial="exact" min="1" max="2" start="1"/>
    <Boolean name="encoder.quantize" valueReference="183" description="The measured joint angles come quantized from encoders of encoder.bits per turn (as the plant&apos;s encoder.quantize): in profile 0 the law then uses their estimate between ticks from the measured velocities, kept within the reported tick (docs/model.md section 7.7); false = exact angles, used as they are" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Int32 name="encoder.bits" valueReference="184" description="Encoder resolution in bits per turn (Baxter: 14), with encoder.quantize" causality="parameter" variability="fixed" initial="exact" min="1" max="31" start="14"/>
    <Float64 name="force.reference_rate" valueReference="185" description="Rate R_f of the internal-force loop&apos;s reference, x/y/moment: in profile 0, until the loop first acts on a measurement, the reference is the measured internal force (error 0: the loop engages without a jump), then it walks to f_d by at most R_f h per step; 0 = the reference is f_d at every step, as in the paper (docs/internal_force.md)" causality="parameter" variability="fixed" initial="exact" min="0" max="1000000" start="30 30 7.5">
      <Dimension start="3"/>
    </Float64>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="21" dependencies=""/>
    <Output valueReference="24" dependencies=""/>
    <Output valueReference="27" dependencies=""/>
    <Output valueReference="30" dependencies=""/>
    <Output valueReference="33" dependencies=""/>
    <Output valueReference="36" dependencies=""/>
    <Output valueReference="39" dependencies=""/>
    <Output valueReference="42" dependencies=""/>
    <Output valueReference="43" dependencies=""/>
    <Output valueReference="46" dependencies=""/>
    <Output valueReference="47" dependencies=""/>
    <Output valueReference="50" dependencies=""/>
    <Output valueReference="51" dependencies=""/>
    <Output valueReference="52" dependencies=""/>
    <Output valueReference="53" dependencies=""/>
    <Output valueReference="54" dependencies=""/>
    <Output valueReference="55" dependencies=""/>
    <Output valueReference="56" dependencies=""/>
    <Output valueReference="60" dependencies=""/>
    <Output valueReference="63" dependencies=""/>
    <Output valueReference="70" dependencies=""/>
    <Output valueReference="73" dependencies=""/>
    <InitialUnknown valueReference="21" dependencies="0 3 6 9 12 15 18 57 58 59 64 67"/>
    <InitialUnknown valueReference="24" dependencies="0 3 6 9 12 15 18 57 58 59 64 67"/>
    <InitialUnknown valueReference="27" dependencies="0 3 6 9 12 15 18 57 58 59 64 67"/>
    <InitialUnknown valueReference="30" dependencies="0 3 6 9 12 15 18 57 58 59 64 67"/>
    <InitialUnknown valueReference="33" dependencies="0 3 6 9 12 15 18 57 58 59 64 67"/>
    <InitialUnknown valueReference="36" dependencies="0 3 6 9 12 15 18 57 58 59 64 67"/>
    <InitialUnknown valueReference="39" dependencies="0 3 6 9 12 15 18 57 58 59 64 67"/>
    <InitialUnknown valueReference="42" dependencies="0 3 6 9 12 15 18 57 58 59 64 67"/>
    <InitialUnknown valueReference="43" dependencies="0 3 6 9 12 15 18 57 58 59 64 67"/>
    <InitialUnknown valueReference="46" dependencies="0 3 6 9 12 15 18 57 58 59 64 67"/>
    <InitialUnknown valueReference="47" dependencies="0 3 6 9 12 15 18 57 58 59 64 67"/>
    <InitialUnknown valueReference="50" dependencies="0 3 6 9 12 15 18 57 58 59 64 67"/>
    <InitialUnknown valueReference="51" dependencies="0 3 6 9 12 15 18 57 58 59 64 67"/>
    <InitialUnknown valueReference="52" dependencies="0 3 6 9 12 15 18 57 58 59 64 67"/>
    <InitialUnknown valueReference="53" dependencies="0 3 6 9 12 15 18 57 58 59 64 67"/>
    <InitialUnknown valueReference="54" dependencies="0 3 6 9 12 15 18 57 58 59 64 67"/>
    <InitialUnknown valueReference="55" dependencies="0 3 6 9 12 15 18 57 58 59 64 67"/>
    <InitialUnknown valueReference="56" dependencies="0 3 6 9 12 15 18 57 58 59 64 67"/>
    <InitialUnknown valueReference="60" dependencies="0 3 6 9 12 15 18 57 58 59 64 67"/>
    <InitialUnknown valueReference="63" dependencies="0 3 6 9 12 15 18 57 58 59 64 67"/>
    <InitialUnknown valueReference="70" dependencies="0 3 6 9 12 15 18 57 58 59 64 67"/>
    <InitialUnknown valueReference="73" dependencies="0 3 6 9 12 15 18 57 58 59 64 67"/>
  </ModelStructure>
</fmiModelDescription>
