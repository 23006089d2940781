# Why each experiment's answer differs from the paper's, as far as it was measured: one
# entry per file of paper/experiments, read by `legforge reproduce paper/experiments --report`
# into the comparison's cause column. `cause` states a measurement (or that none was
# found, and what was tried); `where` names the section of the lab notebook
# (docs/notes/reproduction-notebook.md) that holds the figures and the commands that
# printed them.
# A row without an entry that disagrees with the paper says "no cause measured yet".

2d_C_v_flat:
  cause: >-
    not found: the short thigh is the model's (own controllers 20.6% [19.3, 22.0]) and no
    standard assumption lengthens it (motors, rotor inertia, link mass, friction, commands, 1 ms:
    optimum (0.7, 0.9) or (0.8, 1.0)); left: gains and the generator's scaling with length
  where: "REPRODUCTION.md, 'Which assumption decides the answer'"
2d_C_v_hills_easy:
  cause: "the flat answer's cell (0.7, 0.9), walked (10 falls in 48,600 robots): as flat C_v, not found"
  where: "notebook, 'Easy hills, 2-D'"
2d_C_v_hills_mid:
  cause: "the flat answer's cell (0.7, 0.9), walked (48 falls in 48,600), not established on 2 seeds: as flat C_v"
  where: "notebook, 'Mid hills, 2-D'"
2d_C_v_hills_hard:
  cause: >-
    longer legs measured worse with their own controllers ((1.4, 1.4) 55.9% [53.0, 58.8] dearer, 32%
    falls against 15%); about half the map's long-leg penalty is the meta-policy's
  where: "notebook, 'Hard hills, 2-D'"
2d_C_v_steps_easy:
  cause: "near the flat answer (0.7, 1.0), walked (28 falls in 48,600), not established on 2 seeds: as flat C_v"
  where: "notebook, 'Easy steps, 2-D'"
2d_C_v_steps_mid:
  cause: "a region of 11 cells within one seed's noise around (0.8, 1.0); as flat C_v, not found"
  where: "notebook, 'Mid steps, 2-D'"
2d_C_v_steps_hard:
  cause: >-
    every controller falls in most 20 s episodes (meta 82% at nominal, own controllers 76-94%) and
    the own-controller ranking flips between updates 50 and 100: no design answer
  where: "notebook, 'Hard steps, 2-D'"
2d_C_tau_flat:
  cause: >-
    the shank follows the 5 ms step and the inertia assumptions: at 1 ms, or with twice the
    rotor inertia, the C_tau optimum is (0.6, 0.8); with own controllers the short corner ties
    (0.6, 0.6) against (0.6, 1.0), 1.7% [-0.9, 4.4]
  where: "REPRODUCTION.md, 'Which assumption decides the answer'"
2d_C_tau_hills_easy:
  cause: "the flat answer's cell (0.6, 1.0); the flat shank's cause (the meta-policy's) not checked here"
  where: "notebook, 'Easy hills, 2-D'"
2d_C_tau_hills_mid:
  cause: "the flat answer's cell (0.6, 1.0), not established on 2 seeds; not checked by own controllers"
  where: "notebook, 'Mid hills, 2-D'"
2d_C_tau_hills_hard:
  cause: >-
    near the paper's: the shortest thigh needs least torque but tracks worst (0.245 against 0.205
    m/s), and w_t prices it; our gain larger (27.0% against 16.4%), not explained
  where: "notebook, 'Hard hills, C_tau: CMA-ES'"
2d_C_tau_steps_easy:
  cause: "the flat answer's cell (0.6, 1.1); not checked by own controllers"
  where: "notebook, 'Easy steps, 2-D'"
2d_C_tau_steps_mid:
  cause: "near the flat answer (0.6, 1.2), not established on 2 seeds; not checked by own controllers"
  where: "notebook, 'Mid steps, 2-D'"
2d_C_tau_steps_hard:
  cause: "all four designs measured fall in 79-92% of 20 s episodes: no design answer"
  where: "notebook, 'Hard steps, C_tau: CMA-ES'"
2d_C_p_flat:
  cause: >-
    no gain to place: 0.5% [-2.1, 3.1] with own controllers and 2.6% [-0.3, 5.4] at 1 ms; power
    stays 63-66 W around nominal (torque and joint speed trade)
  where: "notebook, 'Flat ground, C_p: CMA-ES'"
2d_C_p_hills_easy:
  cause: "a short-shank valley as on flat ground; not checked by own controllers"
  where: "notebook, 'Easy hills, 2-D'"
2d_C_p_hills_mid:
  cause: "not established on 2 seeds (7.4% and 12.1%); not checked by own controllers"
  where: "notebook, 'Mid hills, 2-D'"
2d_C_p_hills_hard:
  cause: >-
    power alike along the valley and at nominal (157-164 W): the gain is tracking priced by w_t,
    and with own controllers 2.8% [-1.6, 7.1], not established
  where: "notebook, 'Hard hills, C_p: CMA-ES'"
2d_C_p_steps_easy:
  cause: "the flattest map (spread 36% of nominal), not established on 2 seeds"
  where: "notebook, 'Easy steps, 2-D'"
2d_C_p_steps_mid:
  cause: "not established: about 16 seeds would be needed for a gain of this size"
  where: "notebook, 'The seed-noise floor'"
2d_C_p_steps_hard:
  cause: "the designs measured fall in 81-91% of 20 s episodes: C_p prices walks that end in a fall"
  where: "notebook, 'Hard steps, C_p: CMA-ES'"
4d_C_v_flat:
  cause: >-
    the gears' box (hip [3, 9], knee [4, 12]) excludes the paper's knee 3.54; the gain is the
    shorter lengths' in the first second after a command
  where: "notebook, '4-D flat ground, C_v'"
4d_C_v_hills_mid:
  cause: "the box excludes the paper's knee 3.7; the lengths carry the gain; our hip gear on the box's bound"
  where: "notebook, '4-D mid hills, C_v'"
4d_C_v_steps_mid:
  cause: "the box excludes the paper's knee 3.8; the lengths carry the gain in the first second"
  where: "notebook, '4-D mid steps, C_v'"
4d_C_tau_flat:
  cause: >-
    the box excludes the paper's gears (hip 9.42, knee 3.0); ours sit at hip 3.0, the bound: a
    weaker, lighter low-gear hip cuts torque (8% alone); the gain agrees (45.0% against 48.8%)
  where: "notebook, '4-D flat ground, C_tau'"
4d_C_tau_hills_mid:
  cause: "the box excludes the paper's gears (9.85, 3.1); lengths do most (-24% alone); the gain agrees"
  where: "notebook, '4-D mid hills, C_tau'"
4d_C_tau_steps_mid:
  cause: "the box excludes the paper's gears (9.8, 3.2); the optimum falls in 17% of 20 s episodes against 6%"
  where: "notebook, '4-D mid steps, C_tau'"
4d_C_p_flat:
  cause: "the box excludes the paper's knee 3.2; power falls 8% (65 to 60 W); a third of the gain is the 5 ms step's"
  where: "notebook, '4-D flat ground, C_p'"
4d_C_p_hills_mid:
  cause: "the box excludes the paper's gears (9.63, 3.0); the gears carry the 6% less power; hip on the bound"
  where: "notebook, '4-D mid hills, C_p'"
4d_C_p_steps_mid:
  cause: "the box excludes the paper's gears (9.8, 3.2); power barely moves (-2%): falls separate the designs"
  where: "notebook, '4-D mid steps, C_p'"
anymal_b_torque:
  cause: "no numbers in the paper; the 5 ms map's corner optimum is the step's (at 1 ms the optimum is (0.8, 1.0))"
  where: "notebook, 'Does the 5 ms physics step resolve the costs?'"
anymal_b_power:
  cause: "no numbers in the paper; a longer thigh turns the hip less (HFE 1.22-1.28 against 1.62 rad/s RMS)"
  where: "notebook, 'ANYmal B, flat ground, torque, power and mcot'"
anymal_b_mcot:
  cause: "no numbers in the paper; the power optimum's less power over 7% more mass"
  where: "notebook, 'ANYmal B, flat ground, torque, power and mcot'"
