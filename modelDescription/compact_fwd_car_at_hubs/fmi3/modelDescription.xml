<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="compact_fwd_car_at_hubs" instantiationToken="{87a8be8c-9376-a317-1243-6acdd68f0ed8}" description="Compact FWD car (Renault Megane class), 2nd gear, two-shaft gearbox, unequal drive shafts, cut at the wheel hubs" generationTool="Driveline fmu-build 0.1.0" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="Driveline" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" canBeInstantiatedOnlyOncePerProcess="false" maxOutputDerivativeOrder="0" hasEventMode="false" providesIntermediateUpdate="false" canReturnEarlyAfterIntermediateUpdate="false"/>
  <UnitDefinitions>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="rpm" factor="9.549296585513721"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rpm">
      <BaseUnit s="-1" rad="1" factor="0.10471975511965977"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="N.m/rad">
      <BaseUnit kg="1" m="2" s="-2" rad="-1"/>
    </Unit>
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="s/rad">
      <BaseUnit s="1" rad="-1"/>
    </Unit>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
    </Unit>
    <Unit name="kg/m3">
      <BaseUnit kg="1" m="-3"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logAll" description="Debug messages"/>
    <Category name="logStatusWarning" description="Warnings"/>
    <Category name="logStatusDiscard" description="Steps that could not be completed"/>
    <Category name="logStatusError" description="Errors: bad input, wrong call sequence, invalid parameters"/>
    <Category name="logStatusFatal" description="Internal errors"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="engine_torque" valueReference="1" description="Engine torque acting on node &apos;flywheel&apos;" causality="input" variability="continuous" unit="N.m" start="0"/>
    <Float64 name="wheel_left.load_torque" valueReference="2" description="Torque acting on port &apos;wheel_left&apos; from outside (a tyre&apos;s reaction), positive in the node&apos;s positive sense" causality="input" variability="continuous" unit="N.m" start="0"/>
    <Float64 name="wheel_right.load_torque" valueReference="3" description="Torque acting on port &apos;wheel_right&apos; from outside (a tyre&apos;s reaction), positive in the node&apos;s positive sense" causality="input" variability="continuous" unit="N.m" start="0"/>
    <Float64 name="flywheel.speed" valueReference="4" description="Angular speed of node &apos;flywheel&apos;" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="rpm"/>
    <Float64 name="clutch_hub.speed" valueReference="5" description="Angular speed of node &apos;clutch_hub&apos;" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="rpm"/>
    <Float64 name="primary_shaft.speed" valueReference="6" description="Angular speed of node &apos;primary_shaft&apos;" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="rpm"/>
    <Float64 name="secondary_shaft.speed" valueReference="7" description="Angular speed of node &apos;secondary_shaft&apos;" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="rpm"/>
    <Float64 name="crown.speed" valueReference="8" description="Angular speed of node &apos;crown&apos;" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="rpm"/>
    <Float64 name="wheel_left.speed" valueReference="9" description="Angular speed of node &apos;wheel_left&apos;" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="rpm"/>
    <Float64 name="wheel_right.speed" valueReference="10" description="Angular speed of node &apos;wheel_right&apos;" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="rpm"/>
    <Float64 name="flywheel.angle" valueReference="11" description="Angle of the input node &apos;flywheel&apos; (crank angle)" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="wheel_left.angle" valueReference="12" description="Angle of port &apos;wheel_left&apos;" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="wheel_right.angle" valueReference="13" description="Angle of port &apos;wheel_right&apos;" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Float64 name="clutch.torque" valueReference="14" description="Torque transmitted by element &apos;clutch&apos;" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="driveshaft_left.torque" valueReference="15" description="Torque transmitted by element &apos;driveshaft_left&apos;" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="driveshaft_right.torque" valueReference="16" description="Torque transmitted by element &apos;driveshaft_right&apos;" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="flywheel.inertia" valueReference="17" description="Own inertia of node &apos;flywheel&apos;" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" start="0.15"/>
    <Float64 name="clutch_hub.inertia" valueReference="18" description="Own inertia of node &apos;clutch_hub&apos;" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" start="0.0015"/>
    <Float64 name="primary_shaft.inertia" valueReference="19" description="Own inertia of node &apos;primary_shaft&apos;" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" start="0.002"/>
    <Float64 name="secondary_shaft.inertia" valueReference="20" description="Own inertia of node &apos;secondary_shaft&apos;" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" start="0.003"/>
    <Float64 name="gear2_wheel.inertia" valueReference="21" description="Own inertia of node &apos;gear2_wheel&apos;" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" start="0.0006"/>
    <Float64 name="gear1_wheel.inertia" valueReference="22" description="Own inertia of node &apos;gear1_wheel&apos;" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" start="0.001"/>
    <Float64 name="gear3_pinion.inertia" valueReference="23" description="Own inertia of node &apos;gear3_pinion&apos;" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" start="0.00015"/>
    <Float64 name="gear4_pinion.inertia" valueReference="24" description="Own inertia of node &apos;gear4_pinion&apos;" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" start="0.00025"/>
    <Float64 name="gear5_pinion.inertia" valueReference="25" description="Own inertia of node &apos;gear5_pinion&apos;" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" start="0.00035"/>
    <Float64 name="crown.inertia" valueReference="26" description="Own inertia of node &apos;crown&apos;" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" start="0.03"/>
    <Float64 name="side_left.inertia" valueReference="27" description="Own inertia of node &apos;side_left&apos;" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" start="0.002"/>
    <Float64 name="side_right.inertia" valueReference="28" description="Own inertia of node &apos;side_right&apos;" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" start="0.001"/>
    <Float64 name="shaft_left_in.inertia" valueReference="29" description="Own inertia of node &apos;shaft_left_in&apos;" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" start="0.0003"/>
    <Float64 name="shaft_left_out.inertia" valueReference="30" description="Own inertia of node &apos;shaft_left_out&apos;" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" start="0.0005"/>
    <Float64 name="intermediate_end.inertia" valueReference="31" description="Own inertia of node &apos;intermediate_end&apos;" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" start="0.0015"/>
    <Float64 name="shaft_right_in.inertia" valueReference="32" description="Own inertia of node &apos;shaft_right_in&apos;" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" start="0.0003"/>
    <Float64 name="shaft_right_out.inertia" valueReference="33" description="Own inertia of node &apos;shaft_right_out&apos;" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" start="0.0005"/>
    <Float64 name="wheel_left.inertia" valueReference="34" description="Own inertia of node &apos;wheel_left&apos;" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" start="0.9"/>
    <Float64 name="wheel_right.inertia" valueReference="35" description="Own inertia of node &apos;wheel_right&apos;" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" start="0.9"/>
    <Float64 name="clutch.coast[1].hysteresis" valueReference="36" description="Field &apos;coast[1].hysteresis&apos; of clutch_damper &apos;clutch&apos;" causality="parameter" variability="fixed" initial="exact" unit="N.m" start="2"/>
    <Float64 name="clutch.coast[1].stiffness" valueReference="37" description="Field &apos;coast[1].stiffness&apos; of clutch_damper &apos;clutch&apos;" causality="parameter" variability="fixed" initial="exact" unit="N.m/rad" start="18"/>
    <Float64 name="clutch.coast[1].until" valueReference="38" description="Field &apos;coast[1].until&apos; of clutch_damper &apos;clutch&apos;" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" start="0.0349"/>
    <Float64 name="clutch.coast[2].hysteresis" valueReference="39" description="Field &apos;coast[2].hysteresis&apos; of clutch_damper &apos;clutch&apos;" causality="parameter" variability="fixed" initial="exact" unit="N.m" start="8"/>
    <Float64 name="clutch.coast[2].stiffness" valueReference="40" description="Field &apos;coast[2].stiffness&apos; of clutch_damper &apos;clutch&apos;" causality="parameter" variability="fixed" initial="exact" unit="N.m/rad" start="400"/>
    <Float64 name="clutch.coast[2].until" valueReference="41" description="Field &apos;coast[2].until&apos; of clutch_damper &apos;clutch&apos;" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" start="0.1396"/>
    <Float64 name="clutch.coast[3].hysteresis" valueReference="42" description="Field &apos;coast[3].hysteresis&apos; of clutch_damper &apos;clutch&apos;" causality="parameter" variability="fixed" initial="exact" unit="N.m" start="8"/>
    <Float64 name="clutch.coast[3].stiffness" valueReference="43" description="Field &apos;coast[3].stiffness&apos; of clutch_damper &apos;clutch&apos;" causality="parameter" variability="fixed" initial="exact" unit="N.m/rad" start="20000"/>
    <Float64 name="clutch.coast[3].until" valueReference="44" description="Field &apos;coast[3].until&apos; of clutch_damper &apos;clutch&apos;" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" start="0.16"/>
    <Float64 name="clutch.drive[1].hysteresis" valueReference="45" description="Field &apos;drive[1].hysteresis&apos; of clutch_damper &apos;clutch&apos;" causality="parameter" variability="fixed" initial="exact" unit="N.m" start="2"/>
    <Float64 name="clutch.drive[1].stiffness" valueReference="46" description="Field &apos;drive[1].stiffness&apos; of clutch_damper &apos;clutch&apos;" causality="parameter" variability="fixed" initial="exact" unit="N.m/rad" start="18"/>
    <Float64 name="clutch.drive[1].until" valueReference="47" description="Field &apos;drive[1].until&apos; of clutch_damper &apos;clutch&apos;" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" start="0.0524"/>
    <Float64 name="clutch.drive[2].hysteresis" valueReference="48" description="Field &apos;drive[2].hysteresis&apos; of clutch_damper &apos;clutch&apos;" causality="parameter" variability="fixed" initial="exact" unit="N.m" start="12"/>
    <Float64 name="clutch.drive[2].stiffness" valueReference="49" description="Field &apos;drive[2].stiffness&apos; of clutch_damper &apos;clutch&apos;" causality="parameter" variability="fixed" initial="exact" unit="N.m/rad" start="600"/>
    <Float64 name="clutch.drive[2].until" valueReference="50" description="Field &apos;drive[2].until&apos; of clutch_damper &apos;clutch&apos;" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" start="0.2793"/>
    <Float64 name="clutch.drive[3].hysteresis" valueReference="51" description="Field &apos;drive[3].hysteresis&apos; of clutch_damper &apos;clutch&apos;" causality="parameter" variability="fixed" initial="exact" unit="N.m" start="12"/>
    <Float64 name="clutch.drive[3].stiffness" valueReference="52" description="Field &apos;drive[3].stiffness&apos; of clutch_damper &apos;clutch&apos;" causality="parameter" variability="fixed" initial="exact" unit="N.m/rad" start="20000"/>
    <Float64 name="clutch.drive[3].until" valueReference="53" description="Field &apos;drive[3].until&apos; of clutch_damper &apos;clutch&apos;" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" start="0.3"/>
    <Float64 name="clutch.preload_coast" valueReference="54" description="Field &apos;preload_coast&apos; of clutch_damper &apos;clutch&apos;" causality="parameter" variability="fixed" initial="exact" unit="N.m" start="3"/>
    <Float64 name="clutch.preload_drive" valueReference="55" description="Field &apos;preload_drive&apos; of clutch_damper &apos;clutch&apos;" causality="parameter" variability="fixed" initial="exact" unit="N.m" start="4"/>
    <Float64 name="clutch.smoothing" valueReference="56" description="Field &apos;smoothing&apos; of clutch_damper &apos;clutch&apos;" causality="parameter" variability="fixed" initial="exact" unit="s/rad" start="100"/>
    <Float64 name="input_shaft.density" valueReference="57" description="Field &apos;density&apos; of shaft &apos;input_shaft&apos;" causality="parameter" variability="fixed" initial="exact" unit="kg/m3" start="7850"/>
    <Float64 name="input_shaft.diameter" valueReference="58" description="Field &apos;diameter&apos; of shaft &apos;input_shaft&apos;" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.024"/>
    <Float64 name="input_shaft.length" valueReference="59" description="Field &apos;length&apos; of shaft &apos;input_shaft&apos;" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.16"/>
    <Float64 name="input_shaft.shear_modulus" valueReference="60" description="Field &apos;shear_modulus&apos; of shaft &apos;input_shaft&apos;" causality="parameter" variability="fixed" initial="exact" unit="Pa" start="80000000000"/>
    <Float64 name="mesh2.backlash" valueReference="61" description="Field &apos;backlash&apos; of gear_mesh &apos;mesh2&apos;" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.0001"/>
    <Float64 name="mesh2.damping" valueReference="62" description="Field &apos;damping&apos; of gear_mesh &apos;mesh2&apos;" causality="parameter" variability="fixed" initial="exact" unit="N.s/m" start="1500"/>
    <Float64 name="mesh2.radii[1]" valueReference="63" description="Field &apos;radii[1]&apos; of gear_mesh &apos;mesh2&apos;" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.021639"/>
    <Float64 name="mesh2.radii[2]" valueReference="64" description="Field &apos;radii[2]&apos; of gear_mesh &apos;mesh2&apos;" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.044361"/>
    <Float64 name="mesh2.stiffness" valueReference="65" description="Field &apos;stiffness&apos; of gear_mesh &apos;mesh2&apos;" causality="parameter" variability="fixed" initial="exact" unit="N/m" start="300000000"/>
    <Float64 name="mesh1.backlash" valueReference="66" description="Field &apos;backlash&apos; of gear_mesh &apos;mesh1&apos;" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.0001"/>
    <Float64 name="mesh1.damping" valueReference="67" description="Field &apos;damping&apos; of gear_mesh &apos;mesh1&apos;" causality="parameter" variability="fixed" initial="exact" unit="N.s/m" start="1000"/>
    <Float64 name="mesh1.radii[1]" valueReference="68" description="Field &apos;radii[1]&apos; of gear_mesh &apos;mesh1&apos;" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.01452"/>
    <Float64 name="mesh1.radii[2]" valueReference="69" description="Field &apos;radii[2]&apos; of gear_mesh &apos;mesh1&apos;" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.05148"/>
    <Float64 name="mesh1.stiffness" valueReference="70" description="Field &apos;stiffness&apos; of gear_mesh &apos;mesh1&apos;" causality="parameter" variability="fixed" initial="exact" unit="N/m" start="300000000"/>
    <Float64 name="drag1.constant" valueReference="71" description="Field &apos;constant&apos; of drag &apos;drag1&apos;" causality="parameter" variability="fixed" initial="exact" unit="N.m" start="0.05"/>
    <Float64 name="drag1.viscous" valueReference="72" description="Field &apos;viscous&apos; of drag &apos;drag1&apos;" causality="parameter" variability="fixed" initial="exact" unit="N.m.s/rad" start="0.0002"/>
    <Float64 name="mesh3.backlash" valueReference="73" description="Field &apos;backlash&apos; of gear_mesh &apos;mesh3&apos;" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.0001"/>
    <Float64 name="mesh3.damping" valueReference="74" description="Field &apos;damping&apos; of gear_mesh &apos;mesh3&apos;" causality="parameter" variability="fixed" initial="exact" unit="N.s/m" start="1000"/>
    <Float64 name="mesh3.radii[1]" valueReference="75" description="Field &apos;radii[1]&apos; of gear_mesh &apos;mesh3&apos;" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.027582"/>
    <Float64 name="mesh3.radii[2]" valueReference="76" description="Field &apos;radii[2]&apos; of gear_mesh &apos;mesh3&apos;" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.038418"/>
    <Float64 name="mesh3.stiffness" valueReference="77" description="Field &apos;stiffness&apos; of gear_mesh &apos;mesh3&apos;" causality="parameter" variability="fixed" initial="exact" unit="N/m" start="300000000"/>
    <Float64 name="drag3.constant" valueReference="78" description="Field &apos;constant&apos; of drag &apos;drag3&apos;" causality="parameter" variability="fixed" initial="exact" unit="N.m" start="0.05"/>
    <Float64 name="drag3.viscous" valueReference="79" description="Field &apos;viscous&apos; of drag &apos;drag3&apos;" causality="parameter" variability="fixed" initial="exact" unit="N.m.s/rad" start="0.0002"/>
    <Float64 name="mesh4.backlash" valueReference="80" description="Field &apos;backlash&apos; of gear_mesh &apos;mesh4&apos;" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.0001"/>
    <Float64 name="mesh4.damping" valueReference="81" description="Field &apos;damping&apos; of gear_mesh &apos;mesh4&apos;" causality="parameter" variability="fixed" initial="exact" unit="N.s/m" start="1000"/>
    <Float64 name="mesh4.radii[1]" valueReference="82" description="Field &apos;radii[1]&apos; of gear_mesh &apos;mesh4&apos;" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.032507"/>
    <Float64 name="mesh4.radii[2]" valueReference="83" description="Field &apos;radii[2]&apos; of gear_mesh &apos;mesh4&apos;" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.033493"/>
    <Float64 name="mesh4.stiffness" valueReference="84" description="Field &apos;stiffness&apos; of gear_mesh &apos;mesh4&apos;" causality="parameter" variability="fixed" initial="exact" unit="N/m" start="300000000"/>
    <Float64 name="drag4.constant" valueReference="85" description="Field &apos;constant&apos; of drag &apos;drag4&apos;" causality="parameter" variability="fixed" initial="exact" unit="N.m" start="0.05"/>
    <Float64 name="drag4.viscous" valueReference="86" description="Field &apos;viscous&apos; of drag &apos;drag4&apos;" causality="parameter" variability="fixed" initial="exact" unit="N.m.s/rad" start="0.0002"/>
    <Float64 name="mesh5.backlash" valueReference="87" description="Field &apos;backlash&apos; of gear_mesh &apos;mesh5&apos;" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.0001"/>
    <Float64 name="mesh5.damping" valueReference="88" description="Field &apos;damping&apos; of gear_mesh &apos;mesh5&apos;" causality="parameter" variability="fixed" initial="exact" unit="N.s/m" start="1000"/>
    <Float64 name="mesh5.radii[1]" valueReference="89" description="Field &apos;radii[1]&apos; of gear_mesh &apos;mesh5&apos;" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.036448"/>
    <Float64 name="mesh5.radii[2]" valueReference="90" description="Field &apos;radii[2]&apos; of gear_mesh &apos;mesh5&apos;" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.029552"/>
    <Float64 name="mesh5.stiffness" valueReference="91" description="Field &apos;stiffness&apos; of gear_mesh &apos;mesh5&apos;" causality="parameter" variability="fixed" initial="exact" unit="N/m" start="300000000"/>
    <Float64 name="drag5.constant" valueReference="92" description="Field &apos;constant&apos; of drag &apos;drag5&apos;" causality="parameter" variability="fixed" initial="exact" unit="N.m" start="0.05"/>
    <Float64 name="drag5.viscous" valueReference="93" description="Field &apos;viscous&apos; of drag &apos;drag5&apos;" causality="parameter" variability="fixed" initial="exact" unit="N.m.s/rad" start="0.0002"/>
    <Float64 name="final_drive.backlash" valueReference="94" description="Field &apos;backlash&apos; of gear_mesh &apos;final_drive&apos;" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.00014"/>
    <Float64 name="final_drive.damping" valueReference="95" description="Field &apos;damping&apos; of gear_mesh &apos;final_drive&apos;" causality="parameter" variability="fixed" initial="exact" unit="N.s/m" start="2000"/>
    <Float64 name="final_drive.radii[1]" valueReference="96" description="Field &apos;radii[1]&apos; of gear_mesh &apos;final_drive&apos;" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.027"/>
    <Float64 name="final_drive.radii[2]" valueReference="97" description="Field &apos;radii[2]&apos; of gear_mesh &apos;final_drive&apos;" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.1044"/>
    <Float64 name="final_drive.stiffness" valueReference="98" description="Field &apos;stiffness&apos; of gear_mesh &apos;final_drive&apos;" causality="parameter" variability="fixed" initial="exact" unit="N/m" start="400000000"/>
    <Float64 name="tripod_left.stiffness" valueReference="99" description="Field &apos;stiffness&apos; of spring &apos;tripod_left&apos;" causality="parameter" variability="fixed" initial="exact" unit="N.m/rad" start="40000"/>
    <Float64 name="driveshaft_left.density" valueReference="100" description="Field &apos;density&apos; of shaft &apos;driveshaft_left&apos;" causality="parameter" variability="fixed" initial="exact" unit="kg/m3" start="7850"/>
    <Float64 name="driveshaft_left.diameter" valueReference="101" description="Field &apos;diameter&apos; of shaft &apos;driveshaft_left&apos;" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.026"/>
    <Float64 name="driveshaft_left.length" valueReference="102" description="Field &apos;length&apos; of shaft &apos;driveshaft_left&apos;" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.42"/>
    <Float64 name="driveshaft_left.shear_modulus" valueReference="103" description="Field &apos;shear_modulus&apos; of shaft &apos;driveshaft_left&apos;" causality="parameter" variability="fixed" initial="exact" unit="Pa" start="80000000000"/>
    <Float64 name="cv_left.stiffness" valueReference="104" description="Field &apos;stiffness&apos; of spring &apos;cv_left&apos;" causality="parameter" variability="fixed" initial="exact" unit="N.m/rad" start="60000"/>
    <Float64 name="intermediate_shaft.density" valueReference="105" description="Field &apos;density&apos; of shaft &apos;intermediate_shaft&apos;" causality="parameter" variability="fixed" initial="exact" unit="kg/m3" start="7850"/>
    <Float64 name="intermediate_shaft.diameter" valueReference="106" description="Field &apos;diameter&apos; of shaft &apos;intermediate_shaft&apos;" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.032"/>
    <Float64 name="intermediate_shaft.length" valueReference="107" description="Field &apos;length&apos; of shaft &apos;intermediate_shaft&apos;" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.3"/>
    <Float64 name="intermediate_shaft.shear_modulus" valueReference="108" description="Field &apos;shear_modulus&apos; of shaft &apos;intermediate_shaft&apos;" causality="parameter" variability="fixed" initial="exact" unit="Pa" start="80000000000"/>
    <Float64 name="tripod_right.stiffness" valueReference="109" description="Field &apos;stiffness&apos; of spring &apos;tripod_right&apos;" causality="parameter" variability="fixed" initial="exact" unit="N.m/rad" start="40000"/>
    <Float64 name="driveshaft_right.density" valueReference="110" description="Field &apos;density&apos; of shaft &apos;driveshaft_right&apos;" causality="parameter" variability="fixed" initial="exact" unit="kg/m3" start="7850"/>
    <Float64 name="driveshaft_right.diameter" valueReference="111" description="Field &apos;diameter&apos; of shaft &apos;driveshaft_right&apos;" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.026"/>
    <Float64 name="driveshaft_right.length" valueReference="112" description="Field &apos;length&apos; of shaft &apos;driveshaft_right&apos;" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.44"/>
    <Float64 name="driveshaft_right.shear_modulus" valueReference="113" description="Field &apos;shear_modulus&apos; of shaft &apos;driveshaft_right&apos;" causality="parameter" variability="fixed" initial="exact" unit="Pa" start="80000000000"/>
    <Float64 name="cv_right.stiffness" valueReference="114" description="Field &apos;stiffness&apos; of spring &apos;cv_right&apos;" causality="parameter" variability="fixed" initial="exact" unit="N.m/rad" start="60000"/>
    <Float64 name="solver.modal_damping" valueReference="115" description="Damping ratio on every elastic mode (rigid-body modes undamped)" causality="parameter" variability="fixed" initial="exact" start="0.06"/>
    <Int32 name="solver.modes" valueReference="116" description="Number of retained modes, rigid-body modes included (pseudo-modal solver; 0: no count limit, the modes up to solver.max_frequency; a count alone replaces the default frequency limit)" causality="parameter" variability="fixed" initial="exact" start="0"/>
    <Float64 name="solver.max_frequency" valueReference="117" description="Retain the modes up to this frequency (pseudo-modal solver; with solver.modes, both limits; 0: 1/(10 solver.step) when solver.modes is 0, none otherwise), plus the static-correction modes of closed contacts" causality="parameter" variability="fixed" initial="exact" unit="Hz" start="0"/>
    <Float64 name="solver.step" valueReference="118" description="Internal integration step (the last of a communication step that is not a multiple of it is shortened)" causality="parameter" variability="fixed" initial="exact" unit="s" start="0.0001"/>
    <Float64 name="initial_rpm" valueReference="119" description="Engine speed at the start (rigid-body motion at kinematically consistent speeds)" causality="parameter" variability="fixed" initial="exact" unit="rpm" start="1000"/>
    <Float64 name="initial_angle" valueReference="120" description="Angle of the input node (the crank angle) at the start; every other angle follows from the quasi-static deflection relative to it" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" start="0"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="4" dependencies=""/>
    <Output valueReference="5" dependencies=""/>
    <Output valueReference="6" dependencies=""/>
    <Output valueReference="7" dependencies=""/>
    <Output valueReference="8" dependencies=""/>
    <Output valueReference="9" dependencies=""/>
    <Output valueReference="10" dependencies=""/>
    <Output valueReference="11" dependencies=""/>
    <Output valueReference="12" dependencies=""/>
    <Output valueReference="13" dependencies=""/>
    <Output valueReference="14" dependencies=""/>
    <Output valueReference="15" dependencies=""/>
    <Output valueReference="16" dependencies=""/>
    <InitialUnknown valueReference="4"/>
    <InitialUnknown valueReference="5"/>
    <InitialUnknown valueReference="6"/>
    <InitialUnknown valueReference="7"/>
    <InitialUnknown valueReference="8"/>
    <InitialUnknown valueReference="9"/>
    <InitialUnknown valueReference="10"/>
    <InitialUnknown valueReference="11"/>
    <InitialUnknown valueReference="12"/>
    <InitialUnknown valueReference="13"/>
    <InitialUnknown valueReference="14"/>
    <InitialUnknown valueReference="15"/>
    <InitialUnknown valueReference="16"/>
  </ModelStructure>
</fmiModelDescription>
