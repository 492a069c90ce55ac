<?xml version="1.0" encoding="UTF-8"?>
<!-- Aliases of every base type (one valueReference, several names; the start value given once,
     as FMI 2.0 section 2.2.7 asks, so the aliases of an input or a parameter are locals or
     outputs), names with array brackets, Outputs without the Boolean outputs and an empty
     InitialUnknowns: what exporters with alias elimination write. See aliases.c. -->
<fmiModelDescription fmiVersion="2.0" modelName="Aliases" guid="{aliases-1}"
    description="x' = k u with every value under two or more names (see aliases.c)"
    generationTool="hand-written" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="Aliases" canHandleVariableCommunicationStepSize="true"/>
  <TypeDefinitions>
    <SimpleType name="Phase"><Enumeration><Item name="a" value="1"/><Item name="b" value="2"/><Item name="c" value="3"/></Enumeration></SimpleType>
  </TypeDefinitions>
  <DefaultExperiment startTime="0" stopTime="2" stepSize="0.125"/>
  <ModelVariables>
    <!-- 1 --><ScalarVariable name="u[1]" valueReference="0" causality="input"><Real start="0"/></ScalarVariable>
    <!-- 2 --><ScalarVariable name="in.u[1]" valueReference="0"><Real/></ScalarVariable>
    <!-- 3 --><ScalarVariable name="u_out" valueReference="0" causality="output"><Real/></ScalarVariable>
    <!-- 4 --><ScalarVariable name="x" valueReference="1" causality="output"><Real/></ScalarVariable>
    <!-- 5 --><ScalarVariable name="y[1]" valueReference="1" causality="output"><Real/></ScalarVariable>
    <!-- 6 --><ScalarVariable name="bus.y[1]" valueReference="1"><Real/></ScalarVariable>
    <!-- 7 --><ScalarVariable name="k" valueReference="2" causality="parameter" variability="tunable"><Real start="0.5"/></ScalarVariable>
    <!-- 8 --><ScalarVariable name="gain.k" valueReference="2" variability="tunable" initial="calculated"><Real/></ScalarVariable>
    <!-- 9 --><ScalarVariable name="x0" valueReference="3" causality="parameter" variability="fixed"><Real start="0"/></ScalarVariable>
    <!-- 10 --><ScalarVariable name="n" valueReference="0" causality="output" variability="discrete"><Integer/></ScalarVariable>
    <!-- 11 --><ScalarVariable name="count[1]" valueReference="0" causality="output" variability="discrete"><Integer/></ScalarVariable>
    <!-- 12 --><ScalarVariable name="phase" valueReference="1" causality="output" variability="discrete"><Enumeration declaredType="Phase"/></ScalarVariable>
    <!-- 13 --><ScalarVariable name="phase[1]" valueReference="1" causality="output" variability="discrete"><Enumeration declaredType="Phase"/></ScalarVariable>
    <!-- 14 --><ScalarVariable name="on" valueReference="0" causality="output" variability="discrete"><Boolean/></ScalarVariable>
    <!-- 15 --><ScalarVariable name="flag[1]" valueReference="0" causality="output" variability="discrete"><Boolean/></ScalarVariable>
    <!-- 16 --><ScalarVariable name="tag" valueReference="0" causality="parameter" variability="fixed"><String start="n="/></ScalarVariable>
    <!-- 17 --><ScalarVariable name="name.tag" valueReference="0" variability="fixed" initial="calculated"><String/></ScalarVariable>
    <!-- 18 --><ScalarVariable name="label" valueReference="1" causality="output" variability="discrete"><String/></ScalarVariable>
    <!-- 19 --><ScalarVariable name="label[1]" valueReference="1" causality="output" variability="discrete"><String/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="3"/>
      <Unknown index="4"/>
      <Unknown index="10"/>
      <Unknown index="12"/>
      <Unknown index="18"/>
    </Outputs>
    <InitialUnknowns/>
  </ModelStructure>
</fmiModelDescription>
