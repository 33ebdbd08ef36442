# Roughness excitation of the wheel at z = 0: contact force and rail, wheel and sleeper responses per
# unit roughness, F = -r / (alpha_W + alpha_C + alpha_R) with the other vehicle wheels on the rail.
name: roughness_response
excitation: midspan        # midspan | sleeper: where the excited wheel stands
positions: [0.9, 1.8, 3.6] # rail response positions, m from the contact
