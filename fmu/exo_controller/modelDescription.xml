<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="exo_controller" guid="{36ff197a-a864-9036-7240-7955f14adae4}" description="Fixed-time disturbance observer (FTDO) and non-singular terminal sliding-mode fixed-time controller (NTSMC) for a 5-DOF upper-limb exoskeleton (Zhang et al. 2020)" author="exofmu" version="0.1.0" generationTool="exofmu fmi_export" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="exo_controller" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="rad"><BaseUnit rad="1"/></Unit>
    <Unit name="rad/s"><BaseUnit s="-1" rad="1"/></Unit>
    <Unit name="rad/s2"><BaseUnit s="-2" rad="1"/></Unit>
    <Unit name="rad/s3"><BaseUnit s="-3" rad="1"/></Unit>
    <Unit name="N.m"><BaseUnit kg="1" m="2" s="-2"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Calls that return fmi2Error or fmi2Fatal, with the reason (always logged)"/>
    <Category name="logStatusWarning" description="Calls that return fmi2Warning or fmi2Discard"/>
    <Category name="logEvents" description="Lifecycle: instantiation, initialization, termination"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="10.0" stepSize="0.000125"/>
  <ModelVariables>
    <!-- 1 --><ScalarVariable name="q[1]" valueReference="0" causality="input" variability="continuous" description="Measured joint angle">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- 2 --><ScalarVariable name="q[2]" valueReference="1" causality="input" variability="continuous" description="Measured joint angle">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- 3 --><ScalarVariable name="q[3]" valueReference="2" causality="input" variability="continuous" description="Measured joint angle">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- 4 --><ScalarVariable name="q[4]" valueReference="3" causality="input" variability="continuous" description="Measured joint angle">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- 5 --><ScalarVariable name="q[5]" valueReference="4" causality="input" variability="continuous" description="Measured joint angle">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- 6 --><ScalarVariable name="qd[1]" valueReference="5" causality="input" variability="continuous" description="Measured joint velocity">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- 7 --><ScalarVariable name="qd[2]" valueReference="6" causality="input" variability="continuous" description="Measured joint velocity">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- 8 --><ScalarVariable name="qd[3]" valueReference="7" causality="input" variability="continuous" description="Measured joint velocity">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- 9 --><ScalarVariable name="qd[4]" valueReference="8" causality="input" variability="continuous" description="Measured joint velocity">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- 10 --><ScalarVariable name="qd[5]" valueReference="9" causality="input" variability="continuous" description="Measured joint velocity">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- 11 --><ScalarVariable name="q_ref[1]" valueReference="10" causality="input" variability="continuous" description="Reference angle x_d (ignored with use_internal_reference)">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- 12 --><ScalarVariable name="q_ref[2]" valueReference="11" causality="input" variability="continuous" description="Reference angle x_d (ignored with use_internal_reference)">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- 13 --><ScalarVariable name="q_ref[3]" valueReference="12" causality="input" variability="continuous" description="Reference angle x_d (ignored with use_internal_reference)">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- 14 --><ScalarVariable name="q_ref[4]" valueReference="13" causality="input" variability="continuous" description="Reference angle x_d (ignored with use_internal_reference)">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- 15 --><ScalarVariable name="q_ref[5]" valueReference="14" causality="input" variability="continuous" description="Reference angle x_d (ignored with use_internal_reference)">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- 16 --><ScalarVariable name="qd_ref[1]" valueReference="15" causality="input" variability="continuous" description="Reference velocity (ignored with use_internal_reference)">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- 17 --><ScalarVariable name="qd_ref[2]" valueReference="16" causality="input" variability="continuous" description="Reference velocity (ignored with use_internal_reference)">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- 18 --><ScalarVariable name="qd_ref[3]" valueReference="17" causality="input" variability="continuous" description="Reference velocity (ignored with use_internal_reference)">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- 19 --><ScalarVariable name="qd_ref[4]" valueReference="18" causality="input" variability="continuous" description="Reference velocity (ignored with use_internal_reference)">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- 20 --><ScalarVariable name="qd_ref[5]" valueReference="19" causality="input" variability="continuous" description="Reference velocity (ignored with use_internal_reference)">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- 21 --><ScalarVariable name="qdd_ref[1]" valueReference="20" causality="input" variability="continuous" description="Reference acceleration (ignored with use_internal_reference)">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <!-- 22 --><ScalarVariable name="qdd_ref[2]" valueReference="21" causality="input" variability="continuous" description="Reference acceleration (ignored with use_internal_reference)">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <!-- 23 --><ScalarVariable name="qdd_ref[3]" valueReference="22" causality="input" variability="continuous" description="Reference acceleration (ignored with use_internal_reference)">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <!-- 24 --><ScalarVariable name="qdd_ref[4]" valueReference="23" causality="input" variability="continuous" description="Reference acceleration (ignored with use_internal_reference)">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <!-- 25 --><ScalarVariable name="qdd_ref[5]" valueReference="24" causality="input" variability="continuous" description="Reference acceleration (ignored with use_internal_reference)">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <!-- 26 --><ScalarVariable name="tau[1]" valueReference="25" causality="output" variability="continuous" initial="calculated" description="Joint torque tau = M(q) u">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- 27 --><ScalarVariable name="tau[2]" valueReference="26" causality="output" variability="continuous" initial="calculated" description="Joint torque tau = M(q) u">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- 28 --><ScalarVariable name="tau[3]" valueReference="27" causality="output" variability="continuous" initial="calculated" description="Joint torque tau = M(q) u">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- 29 --><ScalarVariable name="tau[4]" valueReference="28" causality="output" variability="continuous" initial="calculated" description="Joint torque tau = M(q) u">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- 30 --><ScalarVariable name="tau[5]" valueReference="29" causality="output" variability="continuous" initial="calculated" description="Joint torque tau = M(q) u">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- 31 --><ScalarVariable name="v_o[1]" valueReference="30" causality="output" variability="continuous" initial="calculated" description="Disturbance estimate v_o">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- 32 --><ScalarVariable name="v_o[2]" valueReference="31" causality="output" variability="continuous" initial="calculated" description="Disturbance estimate v_o">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- 33 --><ScalarVariable name="v_o[3]" valueReference="32" causality="output" variability="continuous" initial="calculated" description="Disturbance estimate v_o">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- 34 --><ScalarVariable name="v_o[4]" valueReference="33" causality="output" variability="continuous" initial="calculated" description="Disturbance estimate v_o">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- 35 --><ScalarVariable name="v_o[5]" valueReference="34" causality="output" variability="continuous" initial="calculated" description="Disturbance estimate v_o">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- 36 --><ScalarVariable name="s[1]" valueReference="35" causality="output" variability="continuous" initial="calculated" description="Sliding variable s = e2^(m1/n1) + a e1^(m2/n2) + b e1^(m3/n3)">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 37 --><ScalarVariable name="s[2]" valueReference="36" causality="output" variability="continuous" initial="calculated" description="Sliding variable s = e2^(m1/n1) + a e1^(m2/n2) + b e1^(m3/n3)">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 38 --><ScalarVariable name="s[3]" valueReference="37" causality="output" variability="continuous" initial="calculated" description="Sliding variable s = e2^(m1/n1) + a e1^(m2/n2) + b e1^(m3/n3)">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 39 --><ScalarVariable name="s[4]" valueReference="38" causality="output" variability="continuous" initial="calculated" description="Sliding variable s = e2^(m1/n1) + a e1^(m2/n2) + b e1^(m3/n3)">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 40 --><ScalarVariable name="s[5]" valueReference="39" causality="output" variability="continuous" initial="calculated" description="Sliding variable s = e2^(m1/n1) + a e1^(m2/n2) + b e1^(m3/n3)">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 41 --><ScalarVariable name="s_o[1]" valueReference="40" causality="output" variability="continuous" initial="calculated" description="Observer sliding variable s_o = e2 - w">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 42 --><ScalarVariable name="s_o[2]" valueReference="41" causality="output" variability="continuous" initial="calculated" description="Observer sliding variable s_o = e2 - w">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 43 --><ScalarVariable name="s_o[3]" valueReference="42" causality="output" variability="continuous" initial="calculated" description="Observer sliding variable s_o = e2 - w">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 44 --><ScalarVariable name="s_o[4]" valueReference="43" causality="output" variability="continuous" initial="calculated" description="Observer sliding variable s_o = e2 - w">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 45 --><ScalarVariable name="s_o[5]" valueReference="44" causality="output" variability="continuous" initial="calculated" description="Observer sliding variable s_o = e2 - w">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 46 --><ScalarVariable name="e1[1]" valueReference="45" causality="output" variability="continuous" initial="calculated" description="Position error q - x_d">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 47 --><ScalarVariable name="e1[2]" valueReference="46" causality="output" variability="continuous" initial="calculated" description="Position error q - x_d">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 48 --><ScalarVariable name="e1[3]" valueReference="47" causality="output" variability="continuous" initial="calculated" description="Position error q - x_d">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 49 --><ScalarVariable name="e1[4]" valueReference="48" causality="output" variability="continuous" initial="calculated" description="Position error q - x_d">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 50 --><ScalarVariable name="e1[5]" valueReference="49" causality="output" variability="continuous" initial="calculated" description="Position error q - x_d">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 51 --><ScalarVariable name="e2[1]" valueReference="50" causality="output" variability="continuous" initial="calculated" description="Velocity error qd - xd_d">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 52 --><ScalarVariable name="e2[2]" valueReference="51" causality="output" variability="continuous" initial="calculated" description="Velocity error qd - xd_d">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 53 --><ScalarVariable name="e2[3]" valueReference="52" causality="output" variability="continuous" initial="calculated" description="Velocity error qd - xd_d">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 54 --><ScalarVariable name="e2[4]" valueReference="53" causality="output" variability="continuous" initial="calculated" description="Velocity error qd - xd_d">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 55 --><ScalarVariable name="e2[5]" valueReference="54" causality="output" variability="continuous" initial="calculated" description="Velocity error qd - xd_d">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 56 --><ScalarVariable name="use_internal_reference" valueReference="55" causality="parameter" variability="fixed" initial="exact" description="Use the internal reference x_d,i = sin(t + i pi/5) instead of the q_ref, qd_ref, qdd_ref inputs">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- 57 --><ScalarVariable name="observer_kind" valueReference="56" causality="parameter" variability="fixed" initial="exact" description="Disturbance observer: 0 none, 1 fixed-time (FTDO, eq 16), 2 finite-time (FTO, section 4.2)">
      <Integer start="1"/>
    </ScalarVariable>
    <!-- 58 --><ScalarVariable name="constant_set" valueReference="57" causality="parameter" variability="fixed" initial="exact" description="Nominal model constants: 1 paper (Tables A1/A2 + Im3), 2 Armstrong">
      <Integer start="1"/>
    </ScalarVariable>
    <!-- 59 --><ScalarVariable name="m1" valueReference="58" causality="parameter" variability="fixed" initial="exact" description="NTSMC exponent m1 (positive odd)">
      <Integer start="5"/>
    </ScalarVariable>
    <!-- 60 --><ScalarVariable name="n1" valueReference="59" causality="parameter" variability="fixed" initial="exact" description="NTSMC exponent n1 (positive odd)">
      <Integer start="3"/>
    </ScalarVariable>
    <!-- 61 --><ScalarVariable name="m2" valueReference="60" causality="parameter" variability="fixed" initial="exact" description="NTSMC exponent m2 (positive odd)">
      <Integer start="7"/>
    </ScalarVariable>
    <!-- 62 --><ScalarVariable name="n2" valueReference="61" causality="parameter" variability="fixed" initial="exact" description="NTSMC exponent n2 (positive odd)">
      <Integer start="5"/>
    </ScalarVariable>
    <!-- 63 --><ScalarVariable name="m3" valueReference="62" causality="parameter" variability="fixed" initial="exact" description="NTSMC exponent m3 (positive odd)">
      <Integer start="9"/>
    </ScalarVariable>
    <!-- 64 --><ScalarVariable name="n3" valueReference="63" causality="parameter" variability="fixed" initial="exact" description="NTSMC exponent n3 (positive odd)">
      <Integer start="5"/>
    </ScalarVariable>
    <!-- 65 --><ScalarVariable name="a" valueReference="64" causality="parameter" variability="tunable" initial="exact" description="Sliding-surface coefficient a (&gt; 0)">
      <Real start="20.0"/>
    </ScalarVariable>
    <!-- 66 --><ScalarVariable name="b" valueReference="65" causality="parameter" variability="tunable" initial="exact" description="Sliding-surface coefficient b (&gt; 0)">
      <Real start="20.0"/>
    </ScalarVariable>
    <!-- 67 --><ScalarVariable name="eta" valueReference="66" causality="parameter" variability="tunable" initial="exact" description="Width of the singularity-avoiding phi (&gt; 0)">
      <Real start="0.01"/>
    </ScalarVariable>
    <!-- 68 --><ScalarVariable name="k1" valueReference="67" causality="parameter" variability="tunable" initial="exact" description="Switching gain k1 (&gt; 0)">
      <Real unit="rad/s2" start="1.0"/>
    </ScalarVariable>
    <!-- 69 --><ScalarVariable name="lambda1" valueReference="68" causality="parameter" variability="tunable" initial="exact" description="FTDO gain lambda1 (&gt; sqrt(2 g))">
      <Real start="20.0"/>
    </ScalarVariable>
    <!-- 70 --><ScalarVariable name="lambda2" valueReference="69" causality="parameter" variability="tunable" initial="exact" description="FTDO gain lambda2 (&gt; 0)">
      <Real start="30.0"/>
    </ScalarVariable>
    <!-- 71 --><ScalarVariable name="p" valueReference="70" causality="parameter" variability="tunable" initial="exact" description="FTDO exponent p (&gt; 1)">
      <Real start="1.5"/>
    </ScalarVariable>
    <!-- 72 --><ScalarVariable name="g" valueReference="71" causality="parameter" variability="tunable" initial="exact" description="FTDO integral gain g (&gt; 4 L)">
      <Real start="20.0"/>
    </ScalarVariable>
    <!-- 73 --><ScalarVariable name="kf1" valueReference="72" causality="parameter" variability="tunable" initial="exact" description="FTO gain kf1 (&gt; 0)">
      <Real start="60.0"/>
    </ScalarVariable>
    <!-- 74 --><ScalarVariable name="kf2" valueReference="73" causality="parameter" variability="tunable" initial="exact" description="FTO gain kf2 (&gt; 0)">
      <Real start="30.0"/>
    </ScalarVariable>
    <!-- 75 --><ScalarVariable name="kf3" valueReference="74" causality="parameter" variability="tunable" initial="exact" description="FTO gain kf3 (&gt; 0)">
      <Real start="40.0"/>
    </ScalarVariable>
    <!-- 76 --><ScalarVariable name="kf4" valueReference="75" causality="parameter" variability="tunable" initial="exact" description="FTO gain kf4 (&gt; 0)">
      <Real start="40.0"/>
    </ScalarVariable>
    <!-- 77 --><ScalarVariable name="disturbance_rate_bound" valueReference="76" causality="parameter" variability="fixed" initial="exact" description="Bound L on |d'| of the lumped disturbance; the FTDO needs g &gt; 4 L">
      <Real unit="rad/s3" start="3.0"/>
    </ScalarVariable>
    <!-- 78 --><ScalarVariable name="w0[1]" valueReference="77" causality="parameter" variability="fixed" initial="exact" description="Initial observer state w(0) (default: e2(0) of section 4.1, so s_o(0) = 0)">
      <Real unit="rad/s" start="-0.8090169943749475"/>
    </ScalarVariable>
    <!-- 79 --><ScalarVariable name="w0[2]" valueReference="78" causality="parameter" variability="fixed" initial="exact" description="Initial observer state w(0) (default: e2(0) of section 4.1, so s_o(0) = 0)">
      <Real unit="rad/s" start="-0.30901699437494745"/>
    </ScalarVariable>
    <!-- 80 --><ScalarVariable name="w0[3]" valueReference="79" causality="parameter" variability="fixed" initial="exact" description="Initial observer state w(0) (default: e2(0) of section 4.1, so s_o(0) = 0)">
      <Real unit="rad/s" start="0.30901699437494734"/>
    </ScalarVariable>
    <!-- 81 --><ScalarVariable name="w0[4]" valueReference="80" causality="parameter" variability="fixed" initial="exact" description="Initial observer state w(0) (default: e2(0) of section 4.1, so s_o(0) = 0)">
      <Real unit="rad/s" start="0.8090169943749473"/>
    </ScalarVariable>
    <!-- 82 --><ScalarVariable name="w0[5]" valueReference="81" causality="parameter" variability="fixed" initial="exact" description="Initial observer state w(0) (default: e2(0) of section 4.1, so s_o(0) = 0)">
      <Real unit="rad/s" start="1.0"/>
    </ScalarVariable>
    <!-- 83 --><ScalarVariable name="z0[1]" valueReference="82" causality="parameter" variability="fixed" initial="exact" description="Initial observer integral state z(0)">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <!-- 84 --><ScalarVariable name="z0[2]" valueReference="83" causality="parameter" variability="fixed" initial="exact" description="Initial observer integral state z(0)">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <!-- 85 --><ScalarVariable name="z0[3]" valueReference="84" causality="parameter" variability="fixed" initial="exact" description="Initial observer integral state z(0)">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <!-- 86 --><ScalarVariable name="z0[4]" valueReference="85" causality="parameter" variability="fixed" initial="exact" description="Initial observer integral state z(0)">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <!-- 87 --><ScalarVariable name="z0[5]" valueReference="86" causality="parameter" variability="fixed" initial="exact" description="Initial observer integral state z(0)">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <!-- 88 --><ScalarVariable name="torque_limited" valueReference="87" causality="parameter" variability="fixed" initial="exact" description="Clip tau to +-tau_max; the observer is then fed the applied (clipped) torque">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- 89 --><ScalarVariable name="tau_max[1]" valueReference="88" causality="parameter" variability="fixed" initial="exact" description="Torque limit of the joint (&gt; 0; used when torque_limited)">
      <Real unit="N.m" start="97.6"/>
    </ScalarVariable>
    <!-- 90 --><ScalarVariable name="tau_max[2]" valueReference="89" causality="parameter" variability="fixed" initial="exact" description="Torque limit of the joint (&gt; 0; used when torque_limited)">
      <Real unit="N.m" start="186.4"/>
    </ScalarVariable>
    <!-- 91 --><ScalarVariable name="tau_max[3]" valueReference="90" causality="parameter" variability="fixed" initial="exact" description="Torque limit of the joint (&gt; 0; used when torque_limited)">
      <Real unit="N.m" start="89.4"/>
    </ScalarVariable>
    <!-- 92 --><ScalarVariable name="tau_max[4]" valueReference="91" causality="parameter" variability="fixed" initial="exact" description="Torque limit of the joint (&gt; 0; used when torque_limited)">
      <Real unit="N.m" start="24.2"/>
    </ScalarVariable>
    <!-- 93 --><ScalarVariable name="tau_max[5]" valueReference="92" causality="parameter" variability="fixed" initial="exact" description="Torque limit of the joint (&gt; 0; used when torque_limited)">
      <Real unit="N.m" start="20.1"/>
    </ScalarVariable>
    <!-- 94 --><ScalarVariable name="switching" valueReference="93" causality="parameter" variability="fixed" initial="exact" description="Switching term of the law: 0 -k1 sgn(s) (paper), 1 boundary layer -k1 sat(s/Phi), 2 super-twisting -k_a |s|^(1/2) sgn(s) + nu, nu' = -k_b sgn(s), 3 implicit Euler -k1 Sgn(s(k+1)) with the observer's implicit step">
      <Integer start="0"/>
    </ScalarVariable>
    <!-- 95 --><ScalarVariable name="boundary_layer_width" valueReference="94" causality="parameter" variability="fixed" initial="exact" description="Boundary-layer width Phi (&gt; 0; used when switching = 1)">
      <Real start="0.1"/>
    </ScalarVariable>
    <!-- 96 --><ScalarVariable name="super_twisting_k_sqrt" valueReference="95" causality="parameter" variability="fixed" initial="exact" description="Super-twisting gain k_a (&gt; 0; used when switching = 2)">
      <Real unit="rad/s2" start="1.5"/>
    </ScalarVariable>
    <!-- 97 --><ScalarVariable name="super_twisting_k_int" valueReference="96" causality="parameter" variability="fixed" initial="exact" description="Super-twisting integral gain k_b (&gt; 0; used when switching = 2)">
      <Real unit="rad/s3" start="1.1"/>
    </ScalarVariable>
    <!-- 98 --><ScalarVariable name="phi_form" valueReference="97" causality="parameter" variability="fixed" initial="exact" description="phi(x)/x factor: 0 as eq (20) (paper), 1 smoothed x/(x^2 + epsilon^2)">
      <Integer start="0"/>
    </ScalarVariable>
    <!-- 99 --><ScalarVariable name="phi_epsilon" valueReference="98" causality="parameter" variability="fixed" initial="exact" description="epsilon of the smoothed phi (&gt; 0; used when phi_form = 1)">
      <Real start="0.3"/>
    </ScalarVariable>
    <!-- 100 --><ScalarVariable name="observer_boundary_layer" valueReference="99" causality="parameter" variability="fixed" initial="exact" description="Boundary layer delta on the observer's s_o/|s_o| factors (0: the paper's observer; &gt; 0: linear inside |s_o| &lt; delta)">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="26" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="27" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="28" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="29" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="30" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="31" dependencies="6 7 8 9 10 16 17 18 19 20" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="32" dependencies="6 7 8 9 10 16 17 18 19 20" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="33" dependencies="6 7 8 9 10 16 17 18 19 20" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="34" dependencies="6 7 8 9 10 16 17 18 19 20" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="35" dependencies="6 7 8 9 10 16 17 18 19 20" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="36" dependencies="1 6 11 16" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="37" dependencies="2 7 12 17" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="38" dependencies="3 8 13 18" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="39" dependencies="4 9 14 19" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="40" dependencies="5 10 15 20" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="41" dependencies="6 7 8 9 10 16 17 18 19 20" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="42" dependencies="6 7 8 9 10 16 17 18 19 20" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="43" dependencies="6 7 8 9 10 16 17 18 19 20" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="44" dependencies="6 7 8 9 10 16 17 18 19 20" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="45" dependencies="6 7 8 9 10 16 17 18 19 20" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="46" dependencies="1 11" dependenciesKind="dependent dependent"/>
      <Unknown index="47" dependencies="2 12" dependenciesKind="dependent dependent"/>
      <Unknown index="48" dependencies="3 13" dependenciesKind="dependent dependent"/>
      <Unknown index="49" dependencies="4 14" dependenciesKind="dependent dependent"/>
      <Unknown index="50" dependencies="5 15" dependenciesKind="dependent dependent"/>
      <Unknown index="51" dependencies="6 16" dependenciesKind="dependent dependent"/>
      <Unknown index="52" dependencies="7 17" dependenciesKind="dependent dependent"/>
      <Unknown index="53" dependencies="8 18" dependenciesKind="dependent dependent"/>
      <Unknown index="54" dependencies="9 19" dependenciesKind="dependent dependent"/>
      <Unknown index="55" dependencies="10 20" dependenciesKind="dependent dependent"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="26" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="27" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="28" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="29" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="30" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="31" dependencies="6 7 8 9 10 16 17 18 19 20" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="32" dependencies="6 7 8 9 10 16 17 18 19 20" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="33" dependencies="6 7 8 9 10 16 17 18 19 20" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="34" dependencies="6 7 8 9 10 16 17 18 19 20" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="35" dependencies="6 7 8 9 10 16 17 18 19 20" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="36" dependencies="1 6 11 16" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="37" dependencies="2 7 12 17" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="38" dependencies="3 8 13 18" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="39" dependencies="4 9 14 19" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="40" dependencies="5 10 15 20" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="41" dependencies="6 7 8 9 10 16 17 18 19 20" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="42" dependencies="6 7 8 9 10 16 17 18 19 20" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="43" dependencies="6 7 8 9 10 16 17 18 19 20" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="44" dependencies="6 7 8 9 10 16 17 18 19 20" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="45" dependencies="6 7 8 9 10 16 17 18 19 20" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="46" dependencies="1 11" dependenciesKind="dependent dependent"/>
      <Unknown index="47" dependencies="2 12" dependenciesKind="dependent dependent"/>
      <Unknown index="48" dependencies="3 13" dependenciesKind="dependent dependent"/>
      <Unknown index="49" dependencies="4 14" dependenciesKind="dependent dependent"/>
      <Unknown index="50" dependencies="5 15" dependenciesKind="dependent dependent"/>
      <Unknown index="51" dependencies="6 16" dependenciesKind="dependent dependent"/>
      <Unknown index="52" dependencies="7 17" dependenciesKind="dependent dependent"/>
      <Unknown index="53" dependencies="8 18" dependenciesKind="dependent dependent"/>
      <Unknown index="54" dependencies="9 19" dependenciesKind="dependent dependent"/>
      <Unknown index="55" dependencies="10 20" dependenciesKind="dependent dependent"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
