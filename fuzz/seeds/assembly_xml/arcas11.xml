<plans>
  <assemblyPlan>
    <assemblyOperation action="base">
      <effect><at part="Box002"/></effect>
    </assemblyOperation>
    <assemblyOperation action="base">
      <effect><at part="Box001"/></effect>
    </assemblyOperation>
    <assemblyOperation action="connection">
      <precondition><at part="Box002"/></precondition>
      <effect><at part="Box011"/></effect>
    </assemblyOperation>
    <assemblyOperation action="connection">
      <precondition><at part="Box002"/></precondition>
      <effect><at part="Box010"/></effect>
    </assemblyOperation>
    <assemblyOperation action="connection">
      <precondition><at part="Box001"/></precondition>
      <effect><at part="Box009"/></effect>
    </assemblyOperation>
    <assemblyOperation action="connection">
      <precondition><at part="Box001"/></precondition>
      <effect><at part="Box008"/></effect>
    </assemblyOperation>
    <assemblyOperation action="connection">
      <precondition><at part="Box009"/><at part="Box008"/></precondition>
      <effect><at part="Box007"/></effect>
    </assemblyOperation>
    <assemblyOperation action="connection">
      <precondition><at part="Box009"/><at part="Box008"/></precondition>
      <effect><at part="Box006"/></effect>
    </assemblyOperation>
    <assemblyOperation action="connection">
      <precondition><at part="Box011"/><at part="Box010"/></precondition>
      <effect><at part="Box005"/></effect>
    </assemblyOperation>
    <assemblyOperation action="connection">
      <precondition><at part="Box011"/><at part="Box010"/></precondition>
      <effect><at part="Box004"/></effect>
    </assemblyOperation>
    <assemblyOperation action="connection">
      <precondition><at part="Box011"/><at part="Box010"/><at part="Box009"/><at part="Box008"/></precondition>
      <effect><at part="Box003"/></effect>
    </assemblyOperation>
  </assemblyPlan>
</plans>
