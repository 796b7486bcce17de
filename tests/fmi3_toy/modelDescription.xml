<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="Toy" instantiationToken="{toy-1}">
  <CoSimulation modelIdentifier="Toy" canHandleVariableCommunicationStepSize="true"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <Float64 name="u" valueReference="1" causality="input" start="0 0 0"><Dimension start="3"/></Float64>
    <Float64 name="y" valueReference="2" causality="output"><Dimension start="3"/></Float64>
    <Boolean name="big" valueReference="3" causality="output" variability="discrete"/>
    <Int32 name="mode" valueReference="4" causality="parameter" variability="fixed" start="0"/>
    <Float64 name="gain" valueReference="5" causality="parameter" variability="fixed" start="1 2"><Dimension start="2"/></Float64>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="2"/>
    <Output valueReference="3"/>
  </ModelStructure>
</fmiModelDescription>
