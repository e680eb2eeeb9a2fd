<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="exo_controller" instantiationToken="{cc8f13f1-b4ad-c709-f8cf-db4f252ef7e3}" description="Fixed-time disturbance observer (FTDO) and non-singular terminal sliding-mode fixed-time controller (NTSMC) for a 5-DOF upper-limb exoskeleton (Zhang et al. 2020)" author="exofmu" version="0.1.0" generationTool="exofmu fmi_export" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="exo_controller" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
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
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous" description="Simulation time" unit="s"/>
    <Float64 name="q" valueReference="1" causality="input" variability="continuous" description="Measured joint angle" unit="rad" start="0.0 0.0 0.0 0.0 0.0">
      <Dimension start="5"/>
    </Float64>
    <Float64 name="qd" valueReference="2" causality="input" variability="continuous" description="Measured joint velocity" unit="rad/s" start="0.0 0.0 0.0 0.0 0.0">
      <Dimension start="5"/>
    </Float64>
    <Float64 name="q_ref" valueReference="3" causality="input" variability="continuous" description="Reference angle x_d (ignored with use_internal_reference)" unit="rad" start="0.0 0.0 0.0 0.0 0.0">
      <Dimension start="5"/>
    </Float64>
    <Float64 name="qd_ref" valueReference="4" causality="input" variability="continuous" description="Reference velocity (ignored with use_internal_reference)" unit="rad/s" start="0.0 0.0 0.0 0.0 0.0">
      <Dimension start="5"/>
    </Float64>
    <Float64 name="qdd_ref" valueReference="5" causality="input" variability="continuous" description="Reference acceleration (ignored with use_internal_reference)" unit="rad/s2" start="0.0 0.0 0.0 0.0 0.0">
      <Dimension start="5"/>
    </Float64>
    <Float64 name="tau" valueReference="6" causality="output" variability="continuous" initial="calculated" description="Joint torque tau = M(q) u" unit="N.m">
      <Dimension start="5"/>
    </Float64>
    <Float64 name="v_o" valueReference="7" causality="output" variability="continuous" initial="calculated" description="Disturbance estimate v_o" unit="rad/s2">
      <Dimension start="5"/>
    </Float64>
    <Float64 name="s" valueReference="8" causality="output" variability="continuous" initial="calculated" description="Sliding variable s = e2^(m1/n1) + a e1^(m2/n2) + b e1^(m3/n3)" unit="rad/s">
      <Dimension start="5"/>
    </Float64>
    <Float64 name="s_o" valueReference="9" causality="output" variability="continuous" initial="calculated" description="Observer sliding variable s_o = e2 - w" unit="rad/s">
      <Dimension start="5"/>
    </Float64>
    <Float64 name="e1" valueReference="10" causality="output" variability="continuous" initial="calculated" description="Position error q - x_d" unit="rad">
      <Dimension start="5"/>
    </Float64>
    <Float64 name="e2" valueReference="11" causality="output" variability="continuous" initial="calculated" description="Velocity error qd - xd_d" unit="rad/s">
      <Dimension start="5"/>
    </Float64>
    <Boolean name="use_internal_reference" valueReference="12" causality="parameter" variability="fixed" initial="exact" description="Use the internal reference x_d,i = sin(t + i pi/5) instead of the q_ref, qd_ref, qdd_ref inputs" start="false"/>
    <Int32 name="observer_kind" valueReference="13" causality="parameter" variability="fixed" initial="exact" description="Disturbance observer: 0 none, 1 fixed-time (FTDO, eq 16), 2 finite-time (FTO, section 4.2)" start="1"/>
    <Int32 name="constant_set" valueReference="14" causality="parameter" variability="fixed" initial="exact" description="Nominal model constants: 1 paper (Tables A1/A2 + Im3), 2 Armstrong" start="1"/>
    <Int32 name="m1" valueReference="15" causality="parameter" variability="fixed" initial="exact" description="NTSMC exponent m1 (positive odd)" start="5"/>
    <Int32 name="n1" valueReference="16" causality="parameter" variability="fixed" initial="exact" description="NTSMC exponent n1 (positive odd)" start="3"/>
    <Int32 name="m2" valueReference="17" causality="parameter" variability="fixed" initial="exact" description="NTSMC exponent m2 (positive odd)" start="7"/>
    <Int32 name="n2" valueReference="18" causality="parameter" variability="fixed" initial="exact" description="NTSMC exponent n2 (positive odd)" start="5"/>
    <Int32 name="m3" valueReference="19" causality="parameter" variability="fixed" initial="exact" description="NTSMC exponent m3 (positive odd)" start="9"/>
    <Int32 name="n3" valueReference="20" causality="parameter" variability="fixed" initial="exact" description="NTSMC exponent n3 (positive odd)" start="5"/>
    <Float64 name="a" valueReference="21" causality="parameter" variability="tunable" initial="exact" description="Sliding-surface coefficient a (&gt; 0)" start="20.0"/>
    <Float64 name="b" valueReference="22" causality="parameter" variability="tunable" initial="exact" description="Sliding-surface coefficient b (&gt; 0)" start="20.0"/>
    <Float64 name="eta" valueReference="23" causality="parameter" variability="tunable" initial="exact" description="Width of the singularity-avoiding phi (&gt; 0)" start="0.01"/>
    <Float64 name="k1" valueReference="24" causality="parameter" variability="tunable" initial="exact" description="Switching gain k1 (&gt; 0)" unit="rad/s2" start="1.0"/>
    <Float64 name="lambda1" valueReference="25" causality="parameter" variability="tunable" initial="exact" description="FTDO gain lambda1 (&gt; sqrt(2 g))" start="20.0"/>
    <Float64 name="lambda2" valueReference="26" causality="parameter" variability="tunable" initial="exact" description="FTDO gain lambda2 (&gt; 0)" start="30.0"/>
    <Float64 name="p" valueReference="27" causality="parameter" variability="tunable" initial="exact" description="FTDO exponent p (&gt; 1)" start="1.5"/>
    <Float64 name="g" valueReference="28" causality="parameter" variability="tunable" initial="exact" description="FTDO integral gain g (&gt; 4 L)" start="20.0"/>
    <Float64 name="kf1" valueReference="29" causality="parameter" variability="tunable" initial="exact" description="FTO gain kf1 (&gt; 0)" start="60.0"/>
    <Float64 name="kf2" valueReference="30" causality="parameter" variability="tunable" initial="exact" description="FTO gain kf2 (&gt; 0)" start="30.0"/>
    <Float64 name="kf3" valueReference="31" causality="parameter" variability="tunable" initial="exact" description="FTO gain kf3 (&gt; 0)" start="40.0"/>
    <Float64 name="kf4" valueReference="32" causality="parameter" variability="tunable" initial="exact" description="FTO gain kf4 (&gt; 0)" start="40.0"/>
    <Float64 name="disturbance_rate_bound" valueReference="33" causality="parameter" variability="fixed" initial="exact" description="Bound L on |d'| of the lumped disturbance; the FTDO needs g &gt; 4 L" unit="rad/s3" start="3.0"/>
    <Float64 name="w0" valueReference="34" causality="parameter" variability="fixed" initial="exact" description="Initial observer state w(0) (default: e2(0) of section 4.1, so s_o(0) = 0)" unit="rad/s" start="-0.8090169943749475 -0.30901699437494745 0.30901699437494734 0.8090169943749473 1.0">
      <Dimension start="5"/>
    </Float64>
    <Float64 name="z0" valueReference="35" causality="parameter" variability="fixed" initial="exact" description="Initial observer integral state z(0)" unit="rad/s2" start="0.0 0.0 0.0 0.0 0.0">
      <Dimension start="5"/>
    </Float64>
    <Boolean name="torque_limited" valueReference="36" causality="parameter" variability="fixed" initial="exact" description="Clip tau to +-tau_max; the observer is then fed the applied (clipped) torque" start="false"/>
    <Float64 name="tau_max" valueReference="37" causality="parameter" variability="fixed" initial="exact" description="Torque limit of the joint (&gt; 0; used when torque_limited)" unit="N.m" start="97.6 186.4 89.4 24.2 20.1">
      <Dimension start="5"/>
    </Float64>
    <Int32 name="switching" valueReference="38" causality="parameter" variability="fixed" initial="exact" description="Switching term of the law: 0 -k1 sgn(s) (paper), 1 boundary layer -k1 sat(s/Phi), 2 super-twisting -k_a |s|^(1/2) sgn(s) + nu, nu' = -k_b sgn(s), 3 implicit Euler -k1 Sgn(s(k+1)) with the observer's implicit step" start="0"/>
    <Float64 name="boundary_layer_width" valueReference="39" causality="parameter" variability="fixed" initial="exact" description="Boundary-layer width Phi (&gt; 0; used when switching = 1)" start="0.1"/>
    <Float64 name="super_twisting_k_sqrt" valueReference="40" causality="parameter" variability="fixed" initial="exact" description="Super-twisting gain k_a (&gt; 0; used when switching = 2)" unit="rad/s2" start="1.5"/>
    <Float64 name="super_twisting_k_int" valueReference="41" causality="parameter" variability="fixed" initial="exact" description="Super-twisting integral gain k_b (&gt; 0; used when switching = 2)" unit="rad/s3" start="1.1"/>
    <Int32 name="phi_form" valueReference="42" causality="parameter" variability="fixed" initial="exact" description="phi(x)/x factor: 0 as eq (20) (paper), 1 smoothed x/(x^2 + epsilon^2)" start="0"/>
    <Float64 name="phi_epsilon" valueReference="43" causality="parameter" variability="fixed" initial="exact" description="epsilon of the smoothed phi (&gt; 0; used when phi_form = 1)" start="0.3"/>
    <Float64 name="observer_boundary_layer" valueReference="44" causality="parameter" variability="fixed" initial="exact" description="Boundary layer delta on the observer's s_o/|s_o| factors (0: the paper's observer; &gt; 0: linear inside |s_o| &lt; delta)" unit="rad/s" start="0.0"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="6" dependencies="1 2 3 4 5" dependenciesKind="dependent dependent dependent dependent dependent"/>
    <Output valueReference="7" dependencies="2 4" dependenciesKind="dependent dependent"/>
    <Output valueReference="8" dependencies="1 2 3 4" dependenciesKind="dependent dependent dependent dependent"/>
    <Output valueReference="9" dependencies="2 4" dependenciesKind="dependent dependent"/>
    <Output valueReference="10" dependencies="1 3" dependenciesKind="dependent dependent"/>
    <Output valueReference="11" dependencies="2 4" dependenciesKind="dependent dependent"/>
    <InitialUnknown valueReference="6" dependencies="1 2 3 4 5" dependenciesKind="dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="7" dependencies="2 4" dependenciesKind="dependent dependent"/>
    <InitialUnknown valueReference="8" dependencies="1 2 3 4" dependenciesKind="dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="9" dependencies="2 4" dependenciesKind="dependent dependent"/>
    <InitialUnknown valueReference="10" dependencies="1 3" dependenciesKind="dependent dependent"/>
    <InitialUnknown valueReference="11" dependencies="2 4" dependenciesKind="dependent dependent"/>
  </ModelStructure>
</fmiModelDescription>
