<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="GannController" guid="{2affa4b1-aeda-b687-4227-cccea7573166}" description="Global adaptive neural-network (GANN) controller of two planar Baxter arms holding one object, with prescribed-performance funnel (Yang et al., IEEE TII 2017); a sampled controller" author="The GANN bimanual FMU authors" version="0.1.0" copyright="Copyright (c) 2026 The GANN bimanual FMU authors" license="MIT" generationTool="fmi2-rs 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="GannController" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
  <LogCategories>
    <Category name="logStatusError" description="Why a call returned fmi2Error or fmi2Fatal (always reported)"/>
    <Category name="logStatusDiscard" description="Why a status request returned fmi2Discard"/>
    <Category name="logWarning" description="Warnings of the model"/>
    <Category name="logInfo" description="Information from the model"/>
    <Category name="logCalls" description="Every FMI function call with its scalar arguments"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="20" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="left.q[1]" valueReference="0" description="Measured angle of the left s0, a component of q_1 (arm 1 of the paper), sampled at the communication point" causality="input" variability="continuous">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="left.q[2]" valueReference="1" description="Measured angle of the left e1, a component of q_1 (arm 1 of the paper), sampled at the communication point" causality="input" variability="continuous">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="left.q[3]" valueReference="2" description="Measured angle of the left w1, a component of q_1 (arm 1 of the paper), sampled at the communication point" causality="input" variability="continuous">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="left.qd[1]" valueReference="3" description="Measured velocity of the left s0, a component of dq_1/dt, sampled at the communication point" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="left.qd[2]" valueReference="4" description="Measured velocity of the left e1, a component of dq_1/dt, sampled at the communication point" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="left.qd[3]" valueReference="5" description="Measured velocity of the left w1, a component of dq_1/dt, sampled at the communication point" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="right.q[1]" valueReference="6" description="Measured angle of the right s0, a component of q_2 (arm 2 of the paper), sampled at the communication point" causality="input" variability="continuous">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="right.q[2]" valueReference="7" description="Measured angle of the right e1, a component of q_2 (arm 2 of the paper), sampled at the communication point" causality="input" variability="continuous">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="right.q[3]" valueReference="8" description="Measured angle of the right w1, a component of q_2 (arm 2 of the paper), sampled at the communication point" causality="input" variability="continuous">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="right.qd[1]" valueReference="9" description="Measured velocity of the right s0, a component of dq_2/dt, sampled at the communication point" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="right.qd[2]" valueReference="10" description="Measured velocity of the right e1, a component of dq_2/dt, sampled at the communication point" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="right.qd[3]" valueReference="11" description="Measured velocity of the right w1, a component of dq_2/dt, sampled at the communication point" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="xd[1]" valueReference="12" description="Desired object pose x_d, eq. (45), x (m, m, rad)" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="xd[2]" valueReference="13" description="Desired object pose x_d, eq. (45), y (m, m, rad)" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="xd[3]" valueReference="14" description="Desired object pose x_d, eq. (45), theta (m, m, rad)" causality="input" variability="continuous">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="xd_dot[1]" valueReference="15" description="Desired object velocity dx_d/dt (analytic), x (m/s, m/s, rad/s)" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="xd_dot[2]" valueReference="16" description="Desired object velocity dx_d/dt (analytic), y (m/s, m/s, rad/s)" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="xd_dot[3]" valueReference="17" description="Desired object velocity dx_d/dt (analytic), theta (m/s, m/s, rad/s)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="xd_ddot[1]" valueReference="18" description="Desired object acceleration d2x_d/dt2 (analytic), x (m/s2, m/s2, rad/s2)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="xd_ddot[2]" valueReference="19" description="Desired object acceleration d2x_d/dt2 (analytic), y (m/s2, m/s2, rad/s2)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="xd_ddot[3]" valueReference="20" description="Desired object acceleration d2x_d/dt2 (analytic), theta (m/s2, m/s2, rad/s2)" causality="input" variability="continuous">
      <Real unit="rad/s2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="left.tau[1]" valueReference="21" description="Joint torque tau_1 of the control law eq. (32), left s0, saturated to +-tau_max; computed from the inputs at t, held over [t, t+h)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="left.tau[2]" valueReference="22" description="Joint torque tau_1 of the control law eq. (32), left e1, saturated to +-tau_max; computed from the inputs at t, held over [t, t+h)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="left.tau[3]" valueReference="23" description="Joint torque tau_1 of the control law eq. (32), left w1, saturated to +-tau_max; computed from the inputs at t, held over [t, t+h)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="right.tau[1]" valueReference="24" description="Joint torque tau_2 of the control law eq. (32), right s0, saturated to +-tau_max; computed from the inputs at t, held over [t, t+h)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="right.tau[2]" valueReference="25" description="Joint torque tau_2 of the control law eq. (32), right e1, saturated to +-tau_max; computed from the inputs at t, held over [t, t+h)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="right.tau[3]" valueReference="26" description="Joint torque tau_2 of the control law eq. (32), right w1, saturated to +-tau_max; computed from the inputs at t, held over [t, t+h)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="e[1]" valueReference="27" description="Tracking error e = xhat - x_d, eq. (8), x (m, m, rad)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="e[2]" valueReference="28" description="Tracking error e = xhat - x_d, eq. (8), y (m, m, rad)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="e[3]" valueReference="29" description="Tracking error e = xhat - x_d, eq. (8), theta (m, m, rad)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="bound_lower[1]" valueReference="30" description="Lower funnel bound phi_a = -beta1 phi, eq. (9), x (m, m, rad)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="bound_lower[2]" valueReference="31" description="Lower funnel bound phi_a = -beta1 phi, eq. (9), y (m, m, rad)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="bound_lower[3]" valueReference="32" description="Lower funnel bound phi_a = -beta1 phi, eq. (9), theta (m, m, rad)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="bound_upper[1]" valueReference="33" description="Upper funnel bound phi_b = beta2 phi, eq. (9), x (m, m, rad)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="bound_upper[2]" valueReference="34" description="Upper funnel bound phi_b = beta2 phi, eq. (9), y (m, m, rad)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="bound_upper[3]" valueReference="35" description="Upper funnel bound phi_b = beta2 phi, eq. (9), theta (m, m, rad)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="xi[1]" valueReference="36" description="Transformed error xi, eqs. (10)-(11), x: e/phi_b if e &gt;= 0 else e/phi_a; &gt;= 1 outside the funnel (reported unclamped)" causality="output" variability="continuous" initial="calculated">
      <Real min="0"/>
    </ScalarVariable>
    <ScalarVariable name="xi[2]" valueReference="37" description="Transformed error xi, eqs. (10)-(11), y: e/phi_b if e &gt;= 0 else e/phi_a; &gt;= 1 outside the funnel (reported unclamped)" causality="output" variability="continuous" initial="calculated">
      <Real min="0"/>
    </ScalarVariable>
    <ScalarVariable name="xi[3]" valueReference="38" description="Transformed error xi, eqs. (10)-(11), theta: e/phi_b if e &gt;= 0 else e/phi_a; &gt;= 1 outside the funnel (reported unclamped)" causality="output" variability="continuous" initial="calculated">
      <Real min="0"/>
    </ScalarVariable>
    <ScalarVariable name="xhat[1]" valueReference="39" description="Object pose estimate xhat = (p_1(q_1) + p_2(q_2))/2 from the rigid-grasp kinematics eq. (1), x (m, m, rad)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="xhat[2]" valueReference="40" description="Object pose estimate xhat = (p_1(q_1) + p_2(q_2))/2 from the rigid-grasp kinematics eq. (1), y (m, m, rad)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="xhat[3]" valueReference="41" description="Object pose estimate xhat = (p_1(q_1) + p_2(q_2))/2 from the rigid-grasp kinematics eq. (1), theta (m, m, rad)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="left.switch_weight" valueReference="42" description="Switching weight M_1 of eq. (30) (Q_1 = M_1 I): 1 inside the NN region, 0 outside, left arm" causality="output" variability="continuous" initial="calculated">
      <Real min="0" max="1"/>
    </ScalarVariable>
    <ScalarVariable name="left.weight_norm[1]" valueReference="43" description="Norm of the NN weight column ||W_1,j|| of eq. (34) for joint s0 of the left arm, after the step&apos;s update" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="left.weight_norm[2]" valueReference="44" description="Norm of the NN weight column ||W_1,j|| of eq. (34) for joint e1 of the left arm, after the step&apos;s update" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="left.weight_norm[3]" valueReference="45" description="Norm of the NN weight column ||W_1,j|| of eq. (34) for joint w1 of the left arm, after the step&apos;s update" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="right.switch_weight" valueReference="46" description="Switching weight M_2 of eq. (30) (Q_2 = M_2 I): 1 inside the NN region, 0 outside, right arm" causality="output" variability="continuous" initial="calculated">
      <Real min="0" max="1"/>
    </ScalarVariable>
    <ScalarVariable name="right.weight_norm[1]" valueReference="47" description="Norm of the NN weight column ||W_2,j|| of eq. (34) for joint s0 of the right arm, after the step&apos;s update" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="right.weight_norm[2]" valueReference="48" description="Norm of the NN weight column ||W_2,j|| of eq. (34) for joint e1 of the right arm, after the step&apos;s update" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="right.weight_norm[3]" valueReference="49" description="Norm of the NN weight column ||W_2,j|| of eq. (34) for joint w1 of the right arm, after the step&apos;s update" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="outside_funnel" valueReference="50" description="Some xi_k &gt;= 1: the error is outside the funnel (P of eq. (15) uses xi clamped to xi_max; one warning per exit)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="left.saturated" valueReference="51" description="Some torque of the left arm exceeded tau_max and was clipped" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="left.outside_nn_domain" valueReference="52" description="M_1 &lt; 1: Z_1 = (q, dq/dt, alpha, dalpha/dt) left the NN active region, the robust term Phi^b of eq. (33) takes part" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="left.near_singular" valueReference="53" description="J_1 is ill conditioned: J_1^+ of eq. (19) is the truncated SVD pseudo-inverse instead of the inverse" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="right.saturated" valueReference="54" description="Some torque of the right arm exceeded tau_max and was clipped" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="right.outside_nn_domain" valueReference="55" description="M_2 &lt; 1: Z_2 = (q, dq/dt, alpha, dalpha/dt) left the NN active region, the robust term Phi^b of eq. (33) takes part" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="right.near_singular" valueReference="56" description="J_2 is ill conditioned: J_2^+ of eq. (19) is the truncated SVD pseudo-inverse instead of the inverse" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="object.x" valueReference="57" description="Measured object position x (connect the plant&apos;s object.x); used when pose.source is 1" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="object.y" valueReference="58" description="Measured object position y (connect the plant&apos;s object.y); used when pose.source is 1" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="object.theta" valueReference="59" description="Measured object heading theta (connect the plant&apos;s object.theta); used when pose.source is 1" causality="input" variability="continuous">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="funnel.relaxation[1]" valueReference="60" description="Widening r of the funnel half-width over eq. (9), x: the bounds are -beta1 (phi + r), beta2 (phi + r); r &gt; 0 after torques saturated (profile 0; 0 in profile 1)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="funnel.relaxation[2]" valueReference="61" description="Widening r of the funnel half-width over eq. (9), y: the bounds are -beta1 (phi + r), beta2 (phi + r); r &gt; 0 after torques saturated (profile 0; 0 in profile 1)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="funnel.relaxation[3]" valueReference="62" description="Widening r of the funnel half-width over eq. (9), theta: the bounds are -beta1 (phi + r), beta2 (phi + r); r &gt; 0 after torques saturated (profile 0; 0 in profile 1)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="funnel.relaxing" valueReference="63" description="A torque saturated at this step, so the funnel clock stands still over it (profile 0; never in profile 1)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="left.f[1]" valueReference="64" description="Measured grasp wrench of the left arm, x (pose-conjugate: force at the object origin, moment about z): F_oe,1 of a wrist sensor, or the plant&apos;s internal force f_1; used only when force.feedback is true; while all six of left.f, right.f are 0 the loop holds its state (no measurement)" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="left.f[2]" valueReference="65" description="Measured grasp wrench of the left arm, y (pose-conjugate: force at the object origin, moment about z): F_oe,1 of a wrist sensor, or the plant&apos;s internal force f_1; used only when force.feedback is true; while all six of left.f, right.f are 0 the loop holds its state (no measurement)" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="left.f[3]" valueReference="66" description="Measured grasp wrench of the left arm, moment (pose-conjugate: force at the object origin, moment about z): F_oe,1 of a wrist sensor, or the plant&apos;s internal force f_1; used only when force.feedback is true; while all six of left.f, right.f are 0 the loop holds its state (no measurement)" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="right.f[1]" valueReference="67" description="Measured grasp wrench of the right arm, x (pose-conjugate: force at the object origin, moment about z): F_oe,2 of a wrist sensor, or the plant&apos;s internal force f_2; used only when force.feedback is true; while all six of left.f, right.f are 0 the loop holds its state (no measurement)" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="right.f[2]" valueReference="68" description="Measured grasp wrench of the right arm, y (pose-conjugate: force at the object origin, moment about z): F_oe,2 of a wrist sensor, or the plant&apos;s internal force f_2; used only when force.feedback is true; while all six of left.f, right.f are 0 the loop holds its state (no measurement)" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="right.f[3]" valueReference="69" description="Measured grasp wrench of the right arm, moment (pose-conjugate: force at the object origin, moment about z): F_oe,2 of a wrist sensor, or the plant&apos;s internal force f_2; used only when force.feedback is true; while all six of left.f, right.f are 0 the loop holds its state (no measurement)" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="force.correction[1]" valueReference="70" description="Internal-force loop correction u, x: the left arm adds -J_1^T u, the right arm +J_2^T u to eq. (32) (0 when force.feedback is false)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="force.correction[2]" valueReference="71" description="Internal-force loop correction u, y: the left arm adds -J_1^T u, the right arm +J_2^T u to eq. (32) (0 when force.feedback is false)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="force.correction[3]" valueReference="72" description="Internal-force loop correction u, moment: the left arm adds -J_1^T u, the right arm +J_2^T u to eq. (32) (0 when force.feedback is false)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="force.active" valueReference="73" description="The internal-force loop runs on a measurement: force.feedback is true, profile is 0 and left.f, right.f are not all at their start value 0" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="mode" valueReference="74" description="Controller: 0 = GANN eqs. (32)-(34); 1 = u1 (no NN, no robust term, no adaptation); 2 = u2 (u1 and P = 0, sigma = 0); paper Fig. 7" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K1[1]" valueReference="75" description="K_1 diagonal, eq. (19), x" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.01" max="1000" start="10"/>
    </ScalarVariable>
    <ScalarVariable name="K1[2]" valueReference="76" description="K_1 diagonal, eq. (19), y" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.01" max="1000" start="9"/>
    </ScalarVariable>
    <ScalarVariable name="K1[3]" valueReference="77" description="K_1 diagonal, eq. (19), theta" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.01" max="1000" start="9"/>
    </ScalarVariable>
    <ScalarVariable name="left.K2[1]" valueReference="78" description="K_21 diagonal, eq. (32), left s0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.01" max="10000" start="9"/>
    </ScalarVariable>
    <ScalarVariable name="left.K2[2]" valueReference="79" description="K_21 diagonal, eq. (32), left e1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.01" max="10000" start="4.5"/>
    </ScalarVariable>
    <ScalarVariable name="left.K2[3]" valueReference="80" description="K_21 diagonal, eq. (32), left w1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.01" max="10000" start="1.2"/>
    </ScalarVariable>
    <ScalarVariable name="right.K2[1]" valueReference="81" description="K_22 diagonal, eq. (32), right s0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.01" max="10000" start="9"/>
    </ScalarVariable>
    <ScalarVariable name="right.K2[2]" valueReference="82" description="K_22 diagonal, eq. (32), right e1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.01" max="10000" start="4.5"/>
    </ScalarVariable>
    <ScalarVariable name="right.K2[3]" valueReference="83" description="K_22 diagonal, eq. (32), right w1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.01" max="10000" start="1.2"/>
    </ScalarVariable>
    <ScalarVariable name="rho0[1]" valueReference="84" description="rho_0 of the performance function phi, eq. (9), x (m, m, rad)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.0001" max="10" start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="rho0[2]" valueReference="85" description="rho_0 of the performance function phi, eq. (9), y (m, m, rad)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.0001" max="10" start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="rho0[3]" valueReference="86" description="rho_0 of the performance function phi, eq. (9), theta (m, m, rad)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="0.0001" max="10" start="0.4"/>
    </ScalarVariable>
    <ScalarVariable name="rho_inf[1]" valueReference="87" description="rho_inf of eq. (9), x (0 &lt; rho_inf &lt; rho0; m, m, rad)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="1e-5" max="1" start="0.012"/>
    </ScalarVariable>
    <ScalarVariable name="rho_inf[2]" valueReference="88" description="rho_inf of eq. (9), y (0 &lt; rho_inf &lt; rho0; m, m, rad)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="1e-5" max="1" start="0.012"/>
    </ScalarVariable>
    <ScalarVariable name="rho_inf[3]" valueReference="89" description="rho_inf of eq. (9), theta (0 &lt; rho_inf &lt; rho0; m, m, rad)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="1e-5" max="1" start="0.025"/>
    </ScalarVariable>
    <ScalarVariable name="a[1]" valueReference="90" description="Convergence rate a of eq. (9), x" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.001" max="100" start="2.5"/>
    </ScalarVariable>
    <ScalarVariable name="a[2]" valueReference="91" description="Convergence rate a of eq. (9), y" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.001" max="100" start="2.5"/>
    </ScalarVariable>
    <ScalarVariable name="a[3]" valueReference="92" description="Convergence rate a of eq. (9), theta" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.001" max="100" start="2.5"/>
    </ScalarVariable>
    <ScalarVariable name="beta1[1]" valueReference="93" description="beta_1 of phi_a = -beta_1 phi, eq. (9), x" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.01" max="100" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="beta1[2]" valueReference="94" description="beta_1 of phi_a = -beta_1 phi, eq. (9), y" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.01" max="100" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="beta1[3]" valueReference="95" description="beta_1 of phi_a = -beta_1 phi, eq. (9), theta" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.01" max="100" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="beta2[1]" valueReference="96" description="beta_2 of phi_b = beta_2 phi, eq. (9), x" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.01" max="100" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="beta2[2]" valueReference="97" description="beta_2 of phi_b = beta_2 phi, eq. (9), y" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.01" max="100" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="beta2[3]" valueReference="98" description="beta_2 of phi_b = beta_2 phi, eq. (9), theta" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.01" max="100" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="k_a" valueReference="99" description="k_a of sigma_k = sqrt((dphi_a/phi_a)^2 + (dphi_b/phi_b)^2 + k_a), eq. (19)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="1e-6" max="10000" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="left.Theta" valueReference="100" description="Adaptation gain Theta_1 (Theta_1 = diag(Theta), scalar) of eq. (34), left arm" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-6" max="10000" start="2"/>
    </ScalarVariable>
    <ScalarVariable name="left.gamma" valueReference="101" description="Leakage gamma_1 of the adaptation law eq. (34), left arm" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-6" max="1000" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="right.Theta" valueReference="102" description="Adaptation gain Theta_2 (Theta_2 = diag(Theta), scalar) of eq. (34), right arm" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-6" max="10000" start="2"/>
    </ScalarVariable>
    <ScalarVariable name="right.gamma" valueReference="103" description="Leakage gamma_2 of the adaptation law eq. (34), right arm" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-6" max="1000" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="varpi" valueReference="104" description="varpi of the robust term Phi^b = f^U tanh(f^U z / varpi), eq. (33)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.rad/s" min="1e-6" max="1000" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="left.fd[1]" valueReference="105" description="Desired internal force f_d1 of eq. (32), x (object coordinates; N, N, N.m)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" min="-1000" max="1000" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="left.fd[2]" valueReference="106" description="Desired internal force f_d1 of eq. (32), y (object coordinates; N, N, N.m)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" min="-1000" max="1000" start="3"/>
    </ScalarVariable>
    <ScalarVariable name="left.fd[3]" valueReference="107" description="Desired internal force f_d1 of eq. (32), theta (object coordinates; N, N, N.m)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" min="-1000" max="1000" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="right.fd[1]" valueReference="108" description="Desired internal force f_d2 of eq. (32), x (object coordinates; N, N, N.m)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" min="-1000" max="1000" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="right.fd[2]" valueReference="109" description="Desired internal force f_d2 of eq. (32), y (object coordinates; N, N, N.m)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" min="-1000" max="1000" start="-3"/>
    </ScalarVariable>
    <ScalarVariable name="right.fd[3]" valueReference="110" description="Desired internal force f_d2 of eq. (32), theta (object coordinates; N, N, N.m)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" min="-1000" max="1000" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="nn.centres" valueReference="111" description="RBF centres per input dimension, eqs. (23)-(24): n^6 + n^9 nodes per arm (20412 for n = 3)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="2" max="4" start="3"/>
    </ScalarVariable>
    <ScalarVariable name="nn.q_min[1]" valueReference="112" description="Lower end of the NN range (first centre) of the joint angle s0, both arms" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="-6.283185307179586" max="6.283185307179586" start="-1.7"/>
    </ScalarVariable>
    <ScalarVariable name="nn.q_min[2]" valueReference="113" description="Lower end of the NN range (first centre) of the joint angle e1, both arms" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="-6.283185307179586" max="6.283185307179586" start="-1.05"/>
    </ScalarVariable>
    <ScalarVariable name="nn.q_min[3]" valueReference="114" description="Lower end of the NN range (first centre) of the joint angle w1, both arms" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="-6.283185307179586" max="6.283185307179586" start="-1.57"/>
    </ScalarVariable>
    <ScalarVariable name="nn.q_max[1]" valueReference="115" description="Upper end of the NN range (last centre) of the joint angle s0, both arms" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="-6.283185307179586" max="6.283185307179586" start="1.7"/>
    </ScalarVariable>
    <ScalarVariable name="nn.q_max[2]" valueReference="116" description="Upper end of the NN range (last centre) of the joint angle e1, both arms" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="-6.283185307179586" max="6.283185307179586" start="2.61"/>
    </ScalarVariable>
    <ScalarVariable name="nn.q_max[3]" valueReference="117" description="Upper end of the NN range (last centre) of the joint angle w1, both arms" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="-6.283185307179586" max="6.283185307179586" start="2.09"/>
    </ScalarVariable>
    <ScalarVariable name="nn.v_max" valueReference="118" description="NN range [-v_max, v_max] of every velocity-like input (dq/dt, alpha, dalpha/dt)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.01" max="100" start="1.5"/>
    </ScalarVariable>
    <ScalarVariable name="nn.width_scale" valueReference="119" description="Gaussian width vartheta of eq. (24) = centre spacing x width_scale" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.1" max="10" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="switch.d1_scale" valueReference="120" description="d_1 of eq. (31) = d1_scale x half-width of each input&apos;s NN range (&lt; d2_scale)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.01" max="100" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="switch.d2_scale" valueReference="121" description="d_2 of eq. (31) = d2_scale x half-width of each input&apos;s NN range" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.01" max="100" start="1.5"/>
    </ScalarVariable>
    <ScalarVariable name="switch.omega" valueReference="122" description="omega of eq. (31) (&gt;= 1)" causality="parameter" variability="fixed" initial="exact">
      <Real min="1" max="100" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="fU.c0[1]" valueReference="123" description="c0 (&gt; 0) of the known bound f^U_j = c0_j + c1_j ||dalpha/dt|| + c2_j ||dq/dt|| ||alpha|| of eq. (33), joint s0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" min="0.001" max="1000" start="2"/>
    </ScalarVariable>
    <ScalarVariable name="fU.c0[2]" valueReference="124" description="c0 (&gt; 0) of the known bound f^U_j = c0_j + c1_j ||dalpha/dt|| + c2_j ||dq/dt|| ||alpha|| of eq. (33), joint e1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" min="0.001" max="1000" start="2"/>
    </ScalarVariable>
    <ScalarVariable name="fU.c0[3]" valueReference="125" description="c0 (&gt; 0) of the known bound f^U_j = c0_j + c1_j ||dalpha/dt|| + c2_j ||dq/dt|| ||alpha|| of eq. (33), joint w1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" min="0.001" max="1000" start="2"/>
    </ScalarVariable>
    <ScalarVariable name="fU.c1[1]" valueReference="126" description="c1 (&gt;= 0) of the known bound f^U_j = c0_j + c1_j ||dalpha/dt|| + c2_j ||dq/dt|| ||alpha|| of eq. (33), joint s0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s2/rad" min="0" max="1000" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="fU.c1[2]" valueReference="127" description="c1 (&gt;= 0) of the known bound f^U_j = c0_j + c1_j ||dalpha/dt|| + c2_j ||dq/dt|| ||alpha|| of eq. (33), joint e1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s2/rad" min="0" max="1000" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="fU.c1[3]" valueReference="128" description="c1 (&gt;= 0) of the known bound f^U_j = c0_j + c1_j ||dalpha/dt|| + c2_j ||dq/dt|| ||alpha|| of eq. (33), joint w1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s2/rad" min="0" max="1000" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="fU.c2[1]" valueReference="129" description="c2 (&gt;= 0) of the known bound f^U_j = c0_j + c1_j ||dalpha/dt|| + c2_j ||dq/dt|| ||alpha|| of eq. (33), joint s0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s2/rad2" min="0" max="1000" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="fU.c2[2]" valueReference="130" description="c2 (&gt;= 0) of the known bound f^U_j = c0_j + c1_j ||dalpha/dt|| + c2_j ||dq/dt|| ||alpha|| of eq. (33), joint e1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s2/rad2" min="0" max="1000" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="fU.c2[3]" valueReference="131" description="c2 (&gt;= 0) of the known bound f^U_j = c0_j + c1_j ||dalpha/dt|| + c2_j ||dq/dt|| ||alpha|| of eq. (33), joint w1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s2/rad2" min="0" max="1000" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="tau_max[1]" valueReference="132" description="Joint torque limit of s0 (both arms): the torque of eq. (32) is saturated to +-tau_max" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" min="0.001" max="1000" start="50"/>
    </ScalarVariable>
    <ScalarVariable name="tau_max[2]" valueReference="133" description="Joint torque limit of e1 (both arms): the torque of eq. (32) is saturated to +-tau_max" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" min="0.001" max="1000" start="50"/>
    </ScalarVariable>
    <ScalarVariable name="tau_max[3]" valueReference="134" description="Joint torque limit of w1 (both arms): the torque of eq. (32) is saturated to +-tau_max" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" min="0.001" max="1000" start="15"/>
    </ScalarVariable>
    <ScalarVariable name="xi_max" valueReference="135" description="Largest xi used in eq. (15) (0 &lt; xi_max &lt; 1): outside the funnel xi is clamped to it" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.001" max="0.999999" start="0.999"/>
    </ScalarVariable>
    <ScalarVariable name="kin.left.base[1]" valueReference="136" description="Position of the left s0 axis in the base frame, x (controller&apos;s kinematics p_1(q), eq. (1))" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-2" max="2" start="0.064027"/>
    </ScalarVariable>
    <ScalarVariable name="kin.left.base[2]" valueReference="137" description="Position of the left s0 axis in the base frame, y (controller&apos;s kinematics p_1(q), eq. (1))" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-2" max="2" start="0.259027"/>
    </ScalarVariable>
    <ScalarVariable name="kin.left.heading_offset" valueReference="138" description="Heading psi_0 of the left link 1 at s0 = 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="-6.283185307179586" max="6.283185307179586" start="0.7853981633974483"/>
    </ScalarVariable>
    <ScalarVariable name="kin.left.link1[1]" valueReference="139" description="left link 1 vector to the e1 axis in the link&apos;s frame, along" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-2" max="2" start="0.43342"/>
    </ScalarVariable>
    <ScalarVariable name="kin.left.link1[2]" valueReference="140" description="left link 1 vector to the e1 axis in the link&apos;s frame, lateral" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-2" max="2" start="-0.069"/>
    </ScalarVariable>
    <ScalarVariable name="kin.left.link2[1]" valueReference="141" description="left link 2 vector to the w1 axis in the link&apos;s frame, along" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-2" max="2" start="0.37429"/>
    </ScalarVariable>
    <ScalarVariable name="kin.left.link2[2]" valueReference="142" description="left link 2 vector to the w1 axis in the link&apos;s frame, lateral" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-2" max="2" start="-0.01"/>
    </ScalarVariable>
    <ScalarVariable name="kin.left.link3[1]" valueReference="143" description="left link 3 vector to the grasp point in the link&apos;s frame, along" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-2" max="2" start="0.254525"/>
    </ScalarVariable>
    <ScalarVariable name="kin.left.link3[2]" valueReference="144" description="left link 3 vector to the grasp point in the link&apos;s frame, lateral" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-2" max="2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="kin.left.grasp[1]" valueReference="145" description="left grasp point in the object frame, x" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1" max="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="kin.left.grasp[2]" valueReference="146" description="left grasp point in the object frame, y" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1" max="1" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="kin.left.grip_heading" valueReference="147" description="left gripper heading minus object heading" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="-6.283185307179586" max="6.283185307179586" start="-1.5707963267948966"/>
    </ScalarVariable>
    <ScalarVariable name="kin.right.base[1]" valueReference="148" description="Position of the right s0 axis in the base frame, x (controller&apos;s kinematics p_2(q), eq. (1))" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-2" max="2" start="0.064027"/>
    </ScalarVariable>
    <ScalarVariable name="kin.right.base[2]" valueReference="149" description="Position of the right s0 axis in the base frame, y (controller&apos;s kinematics p_2(q), eq. (1))" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-2" max="2" start="-0.259027"/>
    </ScalarVariable>
    <ScalarVariable name="kin.right.heading_offset" valueReference="150" description="Heading psi_0 of the right link 1 at s0 = 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="-6.283185307179586" max="6.283185307179586" start="-0.7853981633974483"/>
    </ScalarVariable>
    <ScalarVariable name="kin.right.link1[1]" valueReference="151" description="right link 1 vector to the e1 axis in the link&apos;s frame, along" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-2" max="2" start="0.43342"/>
    </ScalarVariable>
    <ScalarVariable name="kin.right.link1[2]" valueReference="152" description="right link 1 vector to the e1 axis in the link&apos;s frame, lateral" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-2" max="2" start="0.069"/>
    </ScalarVariable>
    <ScalarVariable name="kin.right.link2[1]" valueReference="153" description="right link 2 vector to the w1 axis in the link&apos;s frame, along" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-2" max="2" start="0.37429"/>
    </ScalarVariable>
    <ScalarVariable name="kin.right.link2[2]" valueReference="154" description="right link 2 vector to the w1 axis in the link&apos;s frame, lateral" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-2" max="2" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="kin.right.link3[1]" valueReference="155" description="right link 3 vector to the grasp point in the link&apos;s frame, along" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-2" max="2" start="0.254525"/>
    </ScalarVariable>
    <ScalarVariable name="kin.right.link3[2]" valueReference="156" description="right link 3 vector to the grasp point in the link&apos;s frame, lateral" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-2" max="2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="kin.right.grasp[1]" valueReference="157" description="right grasp point in the object frame, x" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1" max="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="kin.right.grasp[2]" valueReference="158" description="right grasp point in the object frame, y" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1" max="1" start="-0.05"/>
    </ScalarVariable>
    <ScalarVariable name="kin.right.grip_heading" valueReference="159" description="right gripper heading minus object heading" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="-6.283185307179586" max="6.283185307179586" start="1.5707963267948966"/>
    </ScalarVariable>
    <ScalarVariable name="profile" valueReference="160" description="Control law: 0 = sampled-data law (robust-term slope limited by the step, saturation-aware funnel; docs/robustness.md); 1 = the paper&apos;s law eqs. (32)-(34) exactly" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="pose.source" valueReference="161" description="Object pose: 0 = rigid-grasp kinematics eq. (1); 1 = measured (inputs object.x, object.y, object.theta): e, xi, outside_funnel report x_m - x_d; in profile 0 the law runs on the kinematics plus the low-passed gap to the measurement with the relative-motion term of the two grippers (docs/model.md section 8)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="pose.fusion_time" valueReference="162" description="Time constant T_f of the low-pass (two stages of T_f / 2) of the gap between measured and kinematic pose (pose.source = 1, profile 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0001" max="100" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="sampled.slope_margin" valueReference="163" description="g in (0, 1]: in profile 0 the slope of the robust term of eq. (33) on joint j is at most g m_jj(q) / h" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.001" max="1" start="0.15"/>
    </ScalarVariable>
    <ScalarVariable name="sampled.barrier_step" valueReference="164" description="h_P: in profile 0 the transient control P of eq. (15) acts with the weight min(1, (h_P / h)^2) at step h (docs/robustness.md)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="1e-5" max="1" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="sampled.adot_scale" valueReference="165" description="In profile 0 the network&apos;s alpha-dot inputs and their switching band (31) span adot_scale * nn.v_max (1: the paper&apos;s nn.v_max)" causality="parameter" variability="fixed" initial="exact">
      <Real min="1" max="10" start="3"/>
    </ScalarVariable>
    <ScalarVariable name="force.feedback" valueReference="166" description="Internal-force loop on (profile 0; ignored in profile 1): PI law on f~ = (left.f - right.f)/2 - (f_d1 - f_d2)/2, applied in the null space of the grasp map (docs/internal_force.md)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="force.kp[1]" valueReference="167" description="Proportional gain K_F,P of the internal-force loop, x (N/N, &gt;= 0)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="100" start="8"/>
    </ScalarVariable>
    <ScalarVariable name="force.kp[2]" valueReference="168" description="Proportional gain K_F,P of the internal-force loop, y (N/N, &gt;= 0)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="100" start="8"/>
    </ScalarVariable>
    <ScalarVariable name="force.kp[3]" valueReference="169" description="Proportional gain K_F,P of the internal-force loop, moment (N/N, &gt;= 0)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="100" start="8"/>
    </ScalarVariable>
    <ScalarVariable name="force.ki[1]" valueReference="170" description="Integral gain K_F,I of the internal-force loop, x (&gt;= 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0" max="10000" start="160"/>
    </ScalarVariable>
    <ScalarVariable name="force.ki[2]" valueReference="171" description="Integral gain K_F,I of the internal-force loop, y (&gt;= 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0" max="10000" start="160"/>
    </ScalarVariable>
    <ScalarVariable name="force.ki[3]" valueReference="172" description="Integral gain K_F,I of the internal-force loop, moment (&gt;= 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0" max="10000" start="160"/>
    </ScalarVariable>
    <ScalarVariable name="force.limit[1]" valueReference="173" description="Bound L of the integrator and of the correction u of the internal-force loop, x (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" min="0.001" max="1000" start="20"/>
    </ScalarVariable>
    <ScalarVariable name="force.limit[2]" valueReference="174" description="Bound L of the integrator and of the correction u of the internal-force loop, y (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" min="0.001" max="1000" start="20"/>
    </ScalarVariable>
    <ScalarVariable name="force.limit[3]" valueReference="175" description="Bound L of the integrator and of the correction u of the internal-force loop, moment (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" min="0.001" max="1000" start="5"/>
    </ScalarVariable>
    <ScalarVariable name="force.kp_step" valueReference="176" description="h_FP: in profile 0 at step h the internal-force loop&apos;s proportional gain acts scaled by min(1, sqrt(h_FP / h)) (docs/robustness.md)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="1e-5" max="1" start="0.0005"/>
    </ScalarVariable>
    <ScalarVariable name="force.ki_step" valueReference="177" description="h_FI: in profile 0 at step h the internal-force loop&apos;s integral gain acts scaled by min(1, h_FI / h) (docs/robustness.md)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="1e-5" max="1" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="force.kp_filter" valueReference="178" description="r_F: in profile 0 the internal-force loop&apos;s proportional path acts on f~ low-passed with coefficient min(1, r_F / (1 + c_P K_F,P)), the pole 1 - r_F on a rigid grasp; 0 = no filter (docs/internal_force.md)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1.9" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="force.gate_time" valueReference="179" description="T_g: in profile 0 the internal-force loop&apos;s gate, at most min(M_1, M_2), rises by at most h / T_g per step and falls at once, so that the correction engages smoothly where the arms (re-)enter the NN domain; 0 = the gate is min(M_1, M_2) (docs/internal_force.md)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" max="10" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="tracking" valueReference="180" description="Tracking error of each arm: 0 = shared e = xhat - x_d (paper); 1 = per arm e_i = p_i(q_i) - x_d -+ delta_0/2 (docs/internal_force.md)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="tracking.offset_time" valueReference="181" description="Time constant T_delta of the internal offset delta_0 (low-pass of p_1 - p_2) removed from the per-arm errors; 0 = none (tracking = 1 only)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" max="100" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="threads" valueReference="182" description="Cores the two arms&apos; network passes run on: 1 = one after the other; 2 = the right arm&apos;s on a persistent worker thread of this instance (bit-identical results; for a single run on an otherwise idle core, not for sweeps that fill the cores)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="2" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="encoder.quantize" valueReference="183" description="The measured joint angles come quantized from encoders of encoder.bits per turn (as the plant&apos;s encoder.quantize): in profile 0 the law then uses their estimate between ticks from the measured velocities, kept within the reported tick (docs/model.md section 7.7); false = exact angles, used as they are" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="encoder.bits" valueReference="184" description="Encoder resolution in bits per turn (Baxter: 14), with encoder.quantize" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="31" start="14"/>
    </ScalarVariable>
    <ScalarVariable name="force.reference_rate[1]" valueReference="185" description="Rate R_f of the internal-force loop&apos;s reference, x: in profile 0, until the loop first acts on a measurement, the reference is the measured internal force (error 0: the loop engages without a jump), then it walks to f_d by at most R_f h per step; 0 = the reference is f_d at every step, as in the paper (docs/internal_force.md)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/s" min="0" max="1000000" start="30"/>
    </ScalarVariable>
    <ScalarVariable name="force.reference_rate[2]" valueReference="186" description="Rate R_f of the internal-force loop&apos;s reference, y: in profile 0, until the loop first acts on a measurement, the reference is the measured internal force (error 0: the loop engages without a jump), then it walks to f_d by at most R_f h per step; 0 = the reference is f_d at every step, as in the paper (docs/internal_force.md)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/s" min="0" max="1000000" start="30"/>
    </ScalarVariable>
    <ScalarVariable name="force.reference_rate[3]" valueReference="187" description="Rate R_f of the internal-force loop&apos;s reference, moment: in profile 0, until the loop first acts on a measurement, the reference is the measured internal force (error 0: the loop engages without a jump), then it walks to f_d by at most R_f h per step; 0 = the reference is f_d at every step, as in the paper (docs/internal_force.md)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/s" min="0" max="1000000" start="7.5"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="22" dependencies=""/>
      <Unknown index="23" dependencies=""/>
      <Unknown index="24" dependencies=""/>
      <Unknown index="25" dependencies=""/>
      <Unknown index="26" dependencies=""/>
      <Unknown index="27" dependencies=""/>
      <Unknown index="28" dependencies=""/>
      <Unknown index="29" dependencies=""/>
      <Unknown index="30" dependencies=""/>
      <Unknown index="31" dependencies=""/>
      <Unknown index="32" dependencies=""/>
      <Unknown index="33" dependencies=""/>
      <Unknown index="34" dependencies=""/>
      <Unknown index="35" dependencies=""/>
      <Unknown index="36" dependencies=""/>
      <Unknown index="37" dependencies=""/>
      <Unknown index="38" dependencies=""/>
      <Unknown index="39" dependencies=""/>
      <Unknown index="40" dependencies=""/>
      <Unknown index="41" dependencies=""/>
      <Unknown index="42" dependencies=""/>
      <Unknown index="43" dependencies=""/>
      <Unknown index="44" dependencies=""/>
      <Unknown index="45" dependencies=""/>
      <Unknown index="46" dependencies=""/>
      <Unknown index="47" dependencies=""/>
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
      <Unknown index="61" dependencies=""/>
      <Unknown index="62" dependencies=""/>
      <Unknown index="63" dependencies=""/>
      <Unknown index="64" dependencies=""/>
      <Unknown index="71" dependencies=""/>
      <Unknown index="72" dependencies=""/>
      <Unknown index="73" dependencies=""/>
      <Unknown index="74" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="22" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 58 59 60 65 66 67 68 69 70"/>
      <Unknown index="23" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 58 59 60 65 66 67 68 69 70"/>
      <Unknown index="24" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 58 59 60 65 66 67 68 69 70"/>
      <Unknown index="25" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 58 59 60 65 66 67 68 69 70"/>
      <Unknown index="26" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 58 59 60 65 66 67 68 69 70"/>
      <Unknown index="27" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 58 59 60 65 66 67 68 69 70"/>
      <Unknown index="28" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 58 59 60 65 66 67 68 69 70"/>
      <Unknown index="29" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 58 59 60 65 66 67 68 69 70"/>
      <Unknown index="30" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 58 59 60 65 66 67 68 69 70"/>
      <Unknown index="31" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 58 59 60 65 66 67 68 69 70"/>
      <Unknown index="32" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 58 59 60 65 66 67 68 69 70"/>
      <Unknown index="33" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 58 59 60 65 66 67 68 69 70"/>
      <Unknown index="34" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 58 59 60 65 66 67 68 69 70"/>
      <Unknown index="35" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 58 59 60 65 66 67 68 69 70"/>
      <Unknown index="36" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 58 59 60 65 66 67 68 69 70"/>
      <Unknown index="37" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 58 59 60 65 66 67 68 69 70"/>
      <Unknown index="38" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 58 59 60 65 66 67 68 69 70"/>
      <Unknown index="39" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 58 59 60 65 66 67 68 69 70"/>
      <Unknown index="40" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 58 59 60 65 66 67 68 69 70"/>
      <Unknown index="41" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 58 59 60 65 66 67 68 69 70"/>
      <Unknown index="42" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 58 59 60 65 66 67 68 69 70"/>
      <Unknown index="43" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 58 59 60 65 66 67 68 69 70"/>
      <Unknown index="44" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 58 59 60 65 66 67 68 69 70"/>
      <Unknown index="45" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 58 59 60 65 66 67 68 69 70"/>
      <Unknown index="46" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 58 59 60 65 66 67 68 69 70"/>
      <Unknown index="47" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 58 59 60 65 66 67 68 69 70"/>
      <Unknown index="48" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 58 59 60 65 66 67 68 69 70"/>
      <Unknown index="49" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 58 59 60 65 66 67 68 69 70"/>
      <Unknown index="50" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 58 59 60 65 66 67 68 69 70"/>
      <Unknown index="51" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 58 59 60 65 66 67 68 69 70"/>
      <Unknown index="52" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 58 59 60 65 66 67 68 69 70"/>
      <Unknown index="53" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 58 59 60 65 66 67 68 69 70"/>
      <Unknown index="54" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 58 59 60 65 66 67 68 69 70"/>
      <Unknown index="55" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 58 59 60 65 66 67 68 69 70"/>
      <Unknown index="56" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 58 59 60 65 66 67 68 69 70"/>
      <Unknown index="57" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 58 59 60 65 66 67 68 69 70"/>
      <Unknown index="61" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 58 59 60 65 66 67 68 69 70"/>
      <Unknown index="62" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 58 59 60 65 66 67 68 69 70"/>
      <Unknown index="63" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 58 59 60 65 66 67 68 69 70"/>
      <Unknown index="64" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 58 59 60 65 66 67 68 69 70"/>
      <Unknown index="71" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 58 59 60 65 66 67 68 69 70"/>
      <Unknown index="72" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 58 59 60 65 66 67 68 69 70"/>
      <Unknown index="73" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 58 59 60 65 66 67 68 69 70"/>
      <Unknown index="74" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 58 59 60 65 66 67 68 69 70"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
