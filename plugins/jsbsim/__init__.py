"""The jsbsim plugin: free-flight 6-DOF dynamics (JSBSim) driven by the loads on the bus."""
