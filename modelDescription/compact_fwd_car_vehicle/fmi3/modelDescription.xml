<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="compact_fwd_car" instantiationToken="{aab10959-e358-49e2-71a2-8b0e0cfb95cd}" description="Longitudinal vehicle on slip tyres: Magic Formula with slip relaxation, load transfer, drag, rolling resistance and grade" generationTool="Driveline fmu-build 0.1.0" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="Vehicle" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" canBeInstantiatedOnlyOncePerProcess="false" maxOutputDerivativeOrder="0" hasEventMode="false" providesIntermediateUpdate="false" canReturnEarlyAfterIntermediateUpdate="false"/>
  <UnitDefinitions>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="rpm" factor="9.549296585513721"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
      <DisplayUnit name="km/h" factor="3.6"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="s/m">
      <BaseUnit m="-1" s="1"/>
    </Unit>
    <Unit name="kg/m3">
      <BaseUnit kg="1" m="-3"/>
    </Unit>
    <Unit name="m2">
      <BaseUnit m="2"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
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
    <Float64 name="front_left.speed" valueReference="1" description="Speed of the driven wheel front_left (the driveline&apos;s)" causality="input" variability="continuous" unit="rad/s" displayUnit="rpm" start="0"/>
    <Float64 name="front_right.speed" valueReference="2" description="Speed of the driven wheel front_right (the driveline&apos;s)" causality="input" variability="continuous" unit="rad/s" displayUnit="rpm" start="0"/>
    <Float64 name="grade" valueReference="3" description="Road grade, positive uphill" causality="input" variability="continuous" unit="rad" displayUnit="deg" start="0"/>
    <Float64 name="front_left.torque" valueReference="4" description="Torque of the tyre on wheel front_left, -Fx R (the driveline port&apos;s load)" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="front_left.fx" valueReference="5" description="Longitudinal force of the road on tyre front_left, forward positive" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="front_left.fz" valueReference="6" description="Normal load of tyre front_left" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="front_left.slip" valueReference="7" description="Longitudinal slip of tyre front_left (the relaxed slip)" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="front_right.torque" valueReference="8" description="Torque of the tyre on wheel front_right, -Fx R (the driveline port&apos;s load)" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="front_right.fx" valueReference="9" description="Longitudinal force of the road on tyre front_right, forward positive" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="front_right.fz" valueReference="10" description="Normal load of tyre front_right" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="front_right.slip" valueReference="11" description="Longitudinal slip of tyre front_right (the relaxed slip)" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="rear_left.torque" valueReference="12" description="Torque of the tyre on wheel rear_left, -Fx R (the driveline port&apos;s load)" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="rear_left.fx" valueReference="13" description="Longitudinal force of the road on tyre rear_left, forward positive" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="rear_left.fz" valueReference="14" description="Normal load of tyre rear_left" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="rear_left.slip" valueReference="15" description="Longitudinal slip of tyre rear_left (the relaxed slip)" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="rear_left.speed" valueReference="16" description="Speed of the undriven wheel rear_left" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="rpm"/>
    <Float64 name="rear_right.torque" valueReference="17" description="Torque of the tyre on wheel rear_right, -Fx R (the driveline port&apos;s load)" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="rear_right.fx" valueReference="18" description="Longitudinal force of the road on tyre rear_right, forward positive" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="rear_right.fz" valueReference="19" description="Normal load of tyre rear_right" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="rear_right.slip" valueReference="20" description="Longitudinal slip of tyre rear_right (the relaxed slip)" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="rear_right.speed" valueReference="21" description="Speed of the undriven wheel rear_right" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="rpm"/>
    <Float64 name="vehicle.velocity" valueReference="22" description="Velocity of the vehicle" causality="output" variability="continuous" initial="calculated" unit="m/s" displayUnit="km/h"/>
    <Float64 name="vehicle.position" valueReference="23" description="Distance travelled since the start" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="vehicle.acceleration" valueReference="24" description="Acceleration of the vehicle" causality="output" variability="continuous" initial="calculated" unit="m/s2"/>
    <Float64 name="initial_velocity" valueReference="25" description="Velocity at the start, every wheel rolling without slip (give the driveline&apos;s initial wheel speed times the tyre radius)" causality="parameter" variability="fixed" initial="exact" unit="m/s" displayUnit="km/h" start="3.79"/>
    <Float64 name="air_density" valueReference="26" description="Field &apos;air_density&apos; of the vehicle file" causality="parameter" variability="fixed" initial="exact" unit="kg/m3" start="1.2"/>
    <Float64 name="cg_height" valueReference="27" description="Field &apos;cg_height&apos; of the vehicle file" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.55"/>
    <Float64 name="cg_to_front" valueReference="28" description="Field &apos;cg_to_front&apos; of the vehicle file" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.98"/>
    <Float64 name="drag_area" valueReference="29" description="Field &apos;drag_area&apos; of the vehicle file" causality="parameter" variability="fixed" initial="exact" unit="m2" start="0.64"/>
    <Float64 name="front.tyre.curvature" valueReference="30" description="Field &apos;front.tyre.curvature&apos; of the vehicle file" causality="parameter" variability="fixed" initial="exact" start="0.3"/>
    <Float64 name="front.tyre.friction" valueReference="31" description="Field &apos;front.tyre.friction&apos; of the vehicle file" causality="parameter" variability="fixed" initial="exact" start="1.1"/>
    <Float64 name="front.tyre.radius" valueReference="32" description="Field &apos;front.tyre.radius&apos; of the vehicle file" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.287"/>
    <Float64 name="front.tyre.relaxation_length" valueReference="33" description="Field &apos;front.tyre.relaxation_length&apos; of the vehicle file" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.2"/>
    <Float64 name="front.tyre.rolling_resistance" valueReference="34" description="Field &apos;front.tyre.rolling_resistance&apos; of the vehicle file" causality="parameter" variability="fixed" initial="exact" start="0.012"/>
    <Float64 name="front.tyre.shape" valueReference="35" description="Field &apos;front.tyre.shape&apos; of the vehicle file" causality="parameter" variability="fixed" initial="exact" start="1.65"/>
    <Float64 name="front.tyre.slip_stiffness" valueReference="36" description="Field &apos;front.tyre.slip_stiffness&apos; of the vehicle file" causality="parameter" variability="fixed" initial="exact" start="20"/>
    <Float64 name="gravity" valueReference="37" description="Field &apos;gravity&apos; of the vehicle file" causality="parameter" variability="fixed" initial="exact" unit="m/s2" start="9.81"/>
    <Float64 name="low_speed" valueReference="38" description="Field &apos;low_speed&apos; of the vehicle file" causality="parameter" variability="fixed" initial="exact" unit="m/s" displayUnit="km/h" start="1"/>
    <Float64 name="low_speed_damping" valueReference="39" description="Field &apos;low_speed_damping&apos; of the vehicle file" causality="parameter" variability="fixed" initial="exact" unit="s/m" start="0.02"/>
    <Float64 name="mass" valueReference="40" description="Field &apos;mass&apos; of the vehicle file" causality="parameter" variability="fixed" initial="exact" unit="kg" start="1270"/>
    <Float64 name="rear.tyre.curvature" valueReference="41" description="Field &apos;rear.tyre.curvature&apos; of the vehicle file" causality="parameter" variability="fixed" initial="exact" start="0.3"/>
    <Float64 name="rear.tyre.friction" valueReference="42" description="Field &apos;rear.tyre.friction&apos; of the vehicle file" causality="parameter" variability="fixed" initial="exact" start="1.1"/>
    <Float64 name="rear.tyre.radius" valueReference="43" description="Field &apos;rear.tyre.radius&apos; of the vehicle file" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.287"/>
    <Float64 name="rear.tyre.relaxation_length" valueReference="44" description="Field &apos;rear.tyre.relaxation_length&apos; of the vehicle file" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.2"/>
    <Float64 name="rear.tyre.rolling_resistance" valueReference="45" description="Field &apos;rear.tyre.rolling_resistance&apos; of the vehicle file" causality="parameter" variability="fixed" initial="exact" start="0.012"/>
    <Float64 name="rear.tyre.shape" valueReference="46" description="Field &apos;rear.tyre.shape&apos; of the vehicle file" causality="parameter" variability="fixed" initial="exact" start="1.65"/>
    <Float64 name="rear.tyre.slip_stiffness" valueReference="47" description="Field &apos;rear.tyre.slip_stiffness&apos; of the vehicle file" causality="parameter" variability="fixed" initial="exact" start="20"/>
    <Float64 name="rear.wheel_inertia" valueReference="48" description="Field &apos;rear.wheel_inertia&apos; of the vehicle file" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" start="0.9"/>
    <Float64 name="wheelbase" valueReference="49" description="Field &apos;wheelbase&apos; of the vehicle file" causality="parameter" variability="fixed" initial="exact" unit="m" start="2.58"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="4" dependencies="1 2 3"/>
    <Output valueReference="5" dependencies="1 2 3"/>
    <Output valueReference="6" dependencies="1 2 3"/>
    <Output valueReference="7" dependencies=""/>
    <Output valueReference="8" dependencies="1 2 3"/>
    <Output valueReference="9" dependencies="1 2 3"/>
    <Output valueReference="10" dependencies="1 2 3"/>
    <Output valueReference="11" dependencies=""/>
    <Output valueReference="12" dependencies="1 2 3"/>
    <Output valueReference="13" dependencies="1 2 3"/>
    <Output valueReference="14" dependencies="1 2 3"/>
    <Output valueReference="15" dependencies=""/>
    <Output valueReference="16" dependencies=""/>
    <Output valueReference="17" dependencies="1 2 3"/>
    <Output valueReference="18" dependencies="1 2 3"/>
    <Output valueReference="19" dependencies="1 2 3"/>
    <Output valueReference="20" dependencies=""/>
    <Output valueReference="21" dependencies=""/>
    <Output valueReference="22" dependencies=""/>
    <Output valueReference="23" dependencies=""/>
    <Output valueReference="24" dependencies="1 2 3"/>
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
    <InitialUnknown valueReference="17"/>
    <InitialUnknown valueReference="18"/>
    <InitialUnknown valueReference="19"/>
    <InitialUnknown valueReference="20"/>
    <InitialUnknown valueReference="21"/>
    <InitialUnknown valueReference="22"/>
    <InitialUnknown valueReference="23"/>
    <InitialUnknown valueReference="24"/>
  </ModelStructure>
</fmiModelDescription>
