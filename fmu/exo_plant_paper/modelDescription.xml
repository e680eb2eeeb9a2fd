<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="exo_plant_paper" guid="{a15df7cd-2164-d4e4-1526-22b0eaf12223}" description="The 5-DOF upper-limb exoskeleton arm of Zhang et al. (2020), closed-form corrected model integrated with RK4, under the paper's disturbance and human interaction torque" author="exofmu" version="0.1.0" generationTool="exofmu fmi_export" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="exo_plant_paper" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <!-- 1 --><ScalarVariable name="tau[1]" valueReference="0" causality="input" variability="continuous" description="Commanded joint torque (held over the step)">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- 2 --><ScalarVariable name="tau[2]" valueReference="1" causality="input" variability="continuous" description="Commanded joint torque (held over the step)">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- 3 --><ScalarVariable name="tau[3]" valueReference="2" causality="input" variability="continuous" description="Commanded joint torque (held over the step)">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- 4 --><ScalarVariable name="tau[4]" valueReference="3" causality="input" variability="continuous" description="Commanded joint torque (held over the step)">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- 5 --><ScalarVariable name="tau[5]" valueReference="4" causality="input" variability="continuous" description="Commanded joint torque (held over the step)">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- 6 --><ScalarVariable name="tau_d[1]" valueReference="5" causality="input" variability="continuous" description="Extra external disturbance torque, added to the internal one: the arm feels tau - tau_d - (internal tau_d + tau_h)">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- 7 --><ScalarVariable name="tau_d[2]" valueReference="6" causality="input" variability="continuous" description="Extra external disturbance torque, added to the internal one: the arm feels tau - tau_d - (internal tau_d + tau_h)">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- 8 --><ScalarVariable name="tau_d[3]" valueReference="7" causality="input" variability="continuous" description="Extra external disturbance torque, added to the internal one: the arm feels tau - tau_d - (internal tau_d + tau_h)">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- 9 --><ScalarVariable name="tau_d[4]" valueReference="8" causality="input" variability="continuous" description="Extra external disturbance torque, added to the internal one: the arm feels tau - tau_d - (internal tau_d + tau_h)">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- 10 --><ScalarVariable name="tau_d[5]" valueReference="9" causality="input" variability="continuous" description="Extra external disturbance torque, added to the internal one: the arm feels tau - tau_d - (internal tau_d + tau_h)">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- 11 --><ScalarVariable name="q[1]" valueReference="10" causality="output" variability="continuous" initial="calculated" description="Joint angle">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 12 --><ScalarVariable name="q[2]" valueReference="11" causality="output" variability="continuous" initial="calculated" description="Joint angle">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 13 --><ScalarVariable name="q[3]" valueReference="12" causality="output" variability="continuous" initial="calculated" description="Joint angle">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 14 --><ScalarVariable name="q[4]" valueReference="13" causality="output" variability="continuous" initial="calculated" description="Joint angle">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 15 --><ScalarVariable name="q[5]" valueReference="14" causality="output" variability="continuous" initial="calculated" description="Joint angle">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 16 --><ScalarVariable name="qd[1]" valueReference="15" causality="output" variability="continuous" initial="calculated" description="Joint velocity">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 17 --><ScalarVariable name="qd[2]" valueReference="16" causality="output" variability="continuous" initial="calculated" description="Joint velocity">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 18 --><ScalarVariable name="qd[3]" valueReference="17" causality="output" variability="continuous" initial="calculated" description="Joint velocity">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 19 --><ScalarVariable name="qd[4]" valueReference="18" causality="output" variability="continuous" initial="calculated" description="Joint velocity">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 20 --><ScalarVariable name="qd[5]" valueReference="19" causality="output" variability="continuous" initial="calculated" description="Joint velocity">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 21 --><ScalarVariable name="qdd[1]" valueReference="20" causality="output" variability="continuous" initial="calculated" description="Joint acceleration at the current state under tau - tau_d and the internal load (continuous-time model; direct feedthrough from tau, tau_d)">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- 22 --><ScalarVariable name="qdd[2]" valueReference="21" causality="output" variability="continuous" initial="calculated" description="Joint acceleration at the current state under tau - tau_d and the internal load (continuous-time model; direct feedthrough from tau, tau_d)">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- 23 --><ScalarVariable name="qdd[3]" valueReference="22" causality="output" variability="continuous" initial="calculated" description="Joint acceleration at the current state under tau - tau_d and the internal load (continuous-time model; direct feedthrough from tau, tau_d)">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- 24 --><ScalarVariable name="qdd[4]" valueReference="23" causality="output" variability="continuous" initial="calculated" description="Joint acceleration at the current state under tau - tau_d and the internal load (continuous-time model; direct feedthrough from tau, tau_d)">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- 25 --><ScalarVariable name="qdd[5]" valueReference="24" causality="output" variability="continuous" initial="calculated" description="Joint acceleration at the current state under tau - tau_d and the internal load (continuous-time model; direct feedthrough from tau, tau_d)">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- 26 --><ScalarVariable name="q0[1]" valueReference="25" causality="parameter" variability="fixed" initial="exact" description="Initial joint angle q(0)">
      <Real unit="rad" start="0.1"/>
    </ScalarVariable>
    <!-- 27 --><ScalarVariable name="q0[2]" valueReference="26" causality="parameter" variability="fixed" initial="exact" description="Initial joint angle q(0)">
      <Real unit="rad" start="0.2"/>
    </ScalarVariable>
    <!-- 28 --><ScalarVariable name="q0[3]" valueReference="27" causality="parameter" variability="fixed" initial="exact" description="Initial joint angle q(0)">
      <Real unit="rad" start="0.3"/>
    </ScalarVariable>
    <!-- 29 --><ScalarVariable name="q0[4]" valueReference="28" causality="parameter" variability="fixed" initial="exact" description="Initial joint angle q(0)">
      <Real unit="rad" start="0.4"/>
    </ScalarVariable>
    <!-- 30 --><ScalarVariable name="q0[5]" valueReference="29" causality="parameter" variability="fixed" initial="exact" description="Initial joint angle q(0)">
      <Real unit="rad" start="0.5"/>
    </ScalarVariable>
    <!-- 31 --><ScalarVariable name="qd0[1]" valueReference="30" causality="parameter" variability="fixed" initial="exact" description="Initial joint velocity">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- 32 --><ScalarVariable name="qd0[2]" valueReference="31" causality="parameter" variability="fixed" initial="exact" description="Initial joint velocity">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- 33 --><ScalarVariable name="qd0[3]" valueReference="32" causality="parameter" variability="fixed" initial="exact" description="Initial joint velocity">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- 34 --><ScalarVariable name="qd0[4]" valueReference="33" causality="parameter" variability="fixed" initial="exact" description="Initial joint velocity">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- 35 --><ScalarVariable name="qd0[5]" valueReference="34" causality="parameter" variability="fixed" initial="exact" description="Initial joint velocity">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- 36 --><ScalarVariable name="disturbance_amplitude[1]" valueReference="35" causality="parameter" variability="fixed" initial="exact" description="Amplitude A_i of the internal disturbance tau_d,i = A_i sin(w t)">
      <Real unit="N.m" start="0.5"/>
    </ScalarVariable>
    <!-- 37 --><ScalarVariable name="disturbance_amplitude[2]" valueReference="36" causality="parameter" variability="fixed" initial="exact" description="Amplitude A_i of the internal disturbance tau_d,i = A_i sin(w t)">
      <Real unit="N.m" start="0.5"/>
    </ScalarVariable>
    <!-- 38 --><ScalarVariable name="disturbance_amplitude[3]" valueReference="37" causality="parameter" variability="fixed" initial="exact" description="Amplitude A_i of the internal disturbance tau_d,i = A_i sin(w t)">
      <Real unit="N.m" start="0.5"/>
    </ScalarVariable>
    <!-- 39 --><ScalarVariable name="disturbance_amplitude[4]" valueReference="38" causality="parameter" variability="fixed" initial="exact" description="Amplitude A_i of the internal disturbance tau_d,i = A_i sin(w t)">
      <Real unit="N.m" start="0.5"/>
    </ScalarVariable>
    <!-- 40 --><ScalarVariable name="disturbance_amplitude[5]" valueReference="39" causality="parameter" variability="fixed" initial="exact" description="Amplitude A_i of the internal disturbance tau_d,i = A_i sin(w t)">
      <Real unit="N.m" start="0.5"/>
    </ScalarVariable>
    <!-- 41 --><ScalarVariable name="disturbance_frequency" valueReference="40" causality="parameter" variability="fixed" initial="exact" description="Angular frequency w of the internal disturbance">
      <Real unit="rad/s" start="1.0"/>
    </ScalarVariable>
    <!-- 42 --><ScalarVariable name="k_s" valueReference="41" causality="parameter" variability="fixed" initial="exact" description="Stiffness of the human interaction torque tau_h = k_s (q - x_d) + k_d (qd - xd_d)">
      <Real unit="N.m/rad" start="50.0"/>
    </ScalarVariable>
    <!-- 43 --><ScalarVariable name="k_d" valueReference="42" causality="parameter" variability="fixed" initial="exact" description="Damping of the human interaction torque">
      <Real unit="N.m.s/rad" start="9.47"/>
    </ScalarVariable>
    <!-- 44 --><ScalarVariable name="intent_amplitude" valueReference="43" causality="parameter" variability="fixed" initial="exact" description="Human intent x_d,i = A sin(w t + i phi) + offset: amplitude A">
      <Real unit="rad" start="1.0"/>
    </ScalarVariable>
    <!-- 45 --><ScalarVariable name="intent_frequency" valueReference="44" causality="parameter" variability="fixed" initial="exact" description="Human intent: angular frequency w">
      <Real unit="rad/s" start="1.0"/>
    </ScalarVariable>
    <!-- 46 --><ScalarVariable name="intent_phase_step" valueReference="45" causality="parameter" variability="fixed" initial="exact" description="Human intent: phase phi added per joint">
      <Real unit="rad" start="0.6283185307179586"/>
    </ScalarVariable>
    <!-- 47 --><ScalarVariable name="intent_offset" valueReference="46" causality="parameter" variability="fixed" initial="exact" description="Human intent: constant offset">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- 48 --><ScalarVariable name="max_abs_q" valueReference="47" causality="parameter" variability="fixed" initial="exact" description="Divergence bound: a step ending with |q_i| beyond it is an error (&gt; 0)">
      <Real unit="rad" start="100.0"/>
    </ScalarVariable>
    <!-- 49 --><ScalarVariable name="max_abs_qd" valueReference="48" causality="parameter" variability="fixed" initial="exact" description="Divergence bound: a step ending with |qd_i| beyond it is an error (&gt; 0)">
      <Real unit="rad/s" start="10000.0"/>
    </ScalarVariable>
    <!-- 50 --><ScalarVariable name="constant_set" valueReference="49" causality="parameter" variability="fixed" initial="exact" description="Model constants: 1 paper (Tables A1/A2 + Im3), 2 Armstrong">
      <Integer start="1"/>
    </ScalarVariable>
    <!-- 51 --><ScalarVariable name="rk4_substeps" valueReference="50" causality="parameter" variability="fixed" initial="exact" description="Classical RK4 steps per communication step (1 to 1000)">
      <Integer start="1"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="11" dependencies="" dependenciesKind=""/>
      <Unknown index="12" dependencies="" dependenciesKind=""/>
      <Unknown index="13" dependencies="" dependenciesKind=""/>
      <Unknown index="14" dependencies="" dependenciesKind=""/>
      <Unknown index="15" dependencies="" dependenciesKind=""/>
      <Unknown index="16" dependencies="" dependenciesKind=""/>
      <Unknown index="17" dependencies="" dependenciesKind=""/>
      <Unknown index="18" dependencies="" dependenciesKind=""/>
      <Unknown index="19" dependencies="" dependenciesKind=""/>
      <Unknown index="20" dependencies="" dependenciesKind=""/>
      <Unknown index="21" dependencies="1 2 3 4 5 6 7 8 9 10" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="22" dependencies="1 2 3 4 5 6 7 8 9 10" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="23" dependencies="1 2 3 4 5 6 7 8 9 10" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="24" dependencies="1 2 3 4 5 6 7 8 9 10" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="25" dependencies="1 2 3 4 5 6 7 8 9 10" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="11" dependencies="26" dependenciesKind="dependent"/>
      <Unknown index="12" dependencies="27" dependenciesKind="dependent"/>
      <Unknown index="13" dependencies="28" dependenciesKind="dependent"/>
      <Unknown index="14" dependencies="29" dependenciesKind="dependent"/>
      <Unknown index="15" dependencies="30" dependenciesKind="dependent"/>
      <Unknown index="16" dependencies="31" dependenciesKind="dependent"/>
      <Unknown index="17" dependencies="32" dependenciesKind="dependent"/>
      <Unknown index="18" dependencies="33" dependenciesKind="dependent"/>
      <Unknown index="19" dependencies="34" dependenciesKind="dependent"/>
      <Unknown index="20" dependencies="35" dependenciesKind="dependent"/>
      <Unknown index="21" dependencies="1 2 3 4 5 6 7 8 9 10 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="22" dependencies="1 2 3 4 5 6 7 8 9 10 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="23" dependencies="1 2 3 4 5 6 7 8 9 10 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="24" dependencies="1 2 3 4 5 6 7 8 9 10 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="25" dependencies="1 2 3 4 5 6 7 8 9 10 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
