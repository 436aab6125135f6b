"""The depth-averaged sheet: a thin viscoplastic film spreading on a plate, h(r, t), the model of a slump's late flow.

Once a slump is a sheet a few centimetres thick on a plate a metre wide, the 3D particle model spends most of a
run on a flow that a lubrication model describes with one radial coordinate (Balmforth, Craster and co-workers;
issue 51). :mod:`solver.sheet.lubrication` is that model for a Bingham film on a no-slip plate, with its closed
forms (Huppert's similarity solution, Roussel & Coussot's pancake); the step and the run know nothing of it.

Layer: imports numpy and scipy only (no other solver package), like solver.measure; nothing in the solver imports it.
"""
