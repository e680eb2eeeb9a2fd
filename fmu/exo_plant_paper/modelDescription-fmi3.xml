<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="exo_plant_paper" instantiationToken="{baafa78c-1e58-1522-77ce-da1fe72252e8}" description="The 5-DOF upper-limb exoskeleton arm of Zhang et al. (2020), closed-form corrected model integrated with RK4, under the paper's disturbance and human interaction torque" author="exofmu" version="0.1.0" generationTool="exofmu fmi_export" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="exo_plant_paper" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
  <UnitDefinitions>
    <Unit name="rad"><BaseUnit rad="1"/></Unit>
    <Unit name="rad/s"><BaseUnit s="-1" rad="1"/></Unit>
    <Unit name="rad/s2"><BaseUnit s="-2" rad="1"/></Unit>
    <Unit name="N.m"><BaseUnit kg="1" m="2" s="-2"/></Unit>
    <Unit name="N.m/rad"><BaseUnit kg="1" m="2" s="-2" rad="-1"/></Unit>
    <Unit name="N.m.s/rad"><BaseUnit kg="1" m="2" s="-1" rad="-1"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Calls that return fmi2Error or fmi2Fatal, with the reason (always logged)"/>
    <Category name="logStatusWarning" description="Calls that return fmi2Warning or fmi2Discard"/>
    <Category name="logEvents" description="Lifecycle: instantiation, initialization, termination"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="10.0" stepSize="0.000125"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous" description="Simulation time"/>
    <Float64 name="tau" valueReference="1" causality="input" variability="continuous" description="Commanded joint torque (held over the step)" unit="N.m" start="0.0 0.0 0.0 0.0 0.0">
      <Dimension start="5"/>
    </Float64>
    <Float64 name="tau_d" valueReference="2" causality="input" variability="continuous" description="Extra external disturbance torque, added to the internal one: the arm feels tau - tau_d - (internal tau_d + tau_h)" unit="N.m" start="0.0 0.0 0.0 0.0 0.0">
      <Dimension start="5"/>
    </Float64>
    <Float64 name="q" valueReference="3" causality="output" variability="continuous" initial="calculated" description="Joint angle" unit="rad">
      <Dimension start="5"/>
    </Float64>
    <Float64 name="qd" valueReference="4" causality="output" variability="continuous" initial="calculated" description="Joint velocity" unit="rad/s">
      <Dimension start="5"/>
    </Float64>
    <Float64 name="qdd" valueReference="5" causality="output" variability="continuous" initial="calculated" description="Joint acceleration at the current state under tau - tau_d and the internal load (continuous-time model; direct feedthrough from tau, tau_d)" unit="rad/s2">
      <Dimension start="5"/>
    </Float64>
    <Float64 name="q0" valueReference="6" causality="parameter" variability="fixed" initial="exact" description="Initial joint angle q(0)" unit="rad" start="0.1 0.2 0.3 0.4 0.5">
      <Dimension start="5"/>
    </Float64>
    <Float64 name="qd0" valueReference="7" causality="parameter" variability="fixed" initial="exact" description="Initial joint velocity" unit="rad/s" start="0.0 0.0 0.0 0.0 0.0">
      <Dimension start="5"/>
    </Float64>
    <Float64 name="disturbance_amplitude" valueReference="8" causality="parameter" variability="fixed" initial="exact" description="Amplitude A_i of the internal disturbance tau_d,i = A_i sin(w t)" unit="N.m" start="0.5 0.5 0.5 0.5 0.5">
      <Dimension start="5"/>
    </Float64>
    <Float64 name="disturbance_frequency" valueReference="9" causality="parameter" variability="fixed" initial="exact" description="Angular frequency w of the internal disturbance" unit="rad/s" start="1.0"/>
    <Float64 name="k_s" valueReference="10" causality="parameter" variability="fixed" initial="exact" description="Stiffness of the human interaction torque tau_h = k_s (q - x_d) + k_d (qd - xd_d)" unit="N.m/rad" start="50.0"/>
    <Float64 name="k_d" valueReference="11" causality="parameter" variability="fixed" initial="exact" description="Damping of the human interaction torque" unit="N.m.s/rad" start="9.47"/>
    <Float64 name="intent_amplitude" valueReference="12" causality="parameter" variability="fixed" initial="exact" description="Human intent x_d,i = A sin(w t + i phi) + offset: amplitude A" unit="rad" start="1.0"/>
    <Float64 name="intent_frequency" valueReference="13" causality="parameter" variability="fixed" initial="exact" description="Human intent: angular frequency w" unit="rad/s" start="1.0"/>
    <Float64 name="intent_phase_step" valueReference="14" causality="parameter" variability="fixed" initial="exact" description="Human intent: phase phi added per joint" unit="rad" start="0.6283185307179586"/>
    <Float64 name="intent_offset" valueReference="15" causality="parameter" variability="fixed" initial="exact" description="Human intent: constant offset" unit="rad" start="0.0"/>
    <Float64 name="max_abs_q" valueReference="16" causality="parameter" variability="fixed" initial="exact" description="Divergence bound: a step ending with |q_i| beyond it is an error (&gt; 0)" unit="rad" start="100.0"/>
    <Float64 name="max_abs_qd" valueReference="17" causality="parameter" variability="fixed" initial="exact" description="Divergence bound: a step ending with |qd_i| beyond it is an error (&gt; 0)" unit="rad/s" start="10000.0"/>
    <Int32 name="constant_set" valueReference="18" causality="parameter" variability="fixed" initial="exact" description="Model constants: 1 paper (Tables A1/A2 + Im3), 2 Armstrong" start="1"/>
    <Int32 name="rk4_substeps" valueReference="19" causality="parameter" variability="fixed" initial="exact" description="Classical RK4 steps per communication step (1 to 1000)" start="1"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="3" dependencies="" dependenciesKind=""/>
    <Output valueReference="4" dependencies="" dependenciesKind=""/>
    <Output valueReference="5" dependencies="1 2" dependenciesKind="dependent dependent"/>
    <InitialUnknown valueReference="3" dependencies="6" dependenciesKind="dependent"/>
    <InitialUnknown valueReference="4" dependencies="7" dependenciesKind="dependent"/>
    <InitialUnknown valueReference="5" dependencies="1 2 6 7 8 9 10 11 12 13 14 15 16 17 18 19" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
  </ModelStructure>
</fmiModelDescription>
