"""The depth-averaged sheet: a thin viscoplastic film spreading on a plate, h(r, t), the model of a slump's late flow.

Once a slump is a sheet a few centimetres thick on a plate a metre wide, the 3D particle model spends most of a
run on a flow that a lubrication model describes with one radial coordinate (Balmforth, Craster and co-workers;
issue 51). :mod:`solver.sheet.lubrication` is that model for a Bingham film on a no-slip or friction plate, with
its closed forms (Huppert's similarity solution, Roussel & Coussot's pancake, Barenblatt's sliding plug);
:mod:`solver.sheet.handover` hands a slump's 3D run over to it, as a recorder that the slump template declares
(``run.handover_time``, ``run.handover_depth``). :mod:`solver.sheet.membrane` is the sliding sheet whose plug
carries its in-plane stresses under a traction-free surface (the shallow-shelf equations; Newtonian verified,
Bingham not yet usable: its docstring says why), the reference of the traction-free condition (issue 50).
The step knows nothing of any of them.

Layer: imports solver.core and solver.measure (the recorder protocol, the slump's spread and stop rule), numpy and
scipy; of the solver, only the scene templates import it.
"""
