"""The vtk observer: particle field and lifting surfaces as ParaView (.vtu/.pvd) files."""
