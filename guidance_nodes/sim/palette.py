# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""Materials shared by the cases (linear BGR albedo from sRGB colours)."""
from __future__ import annotations

from guidance_nodes.sim.layout import srgb
from guidance_nodes.sim.scene import Material

# Floors
OAK_PLANKS = Material('oak_planks', srgb(168, 118, 76), 'planks', scale_m=0.16, contrast=0.22,
                      second_bgr=srgb(70, 45, 28), specular=0.08, shininess=40)
GREY_TILES = Material('grey_tiles', srgb(176, 174, 168), 'tiles', scale_m=0.5, contrast=0.06,
                      second_bgr=srgb(120, 118, 112), specular=0.05)
POLISHED_STONE = Material('polished_stone', srgb(206, 194, 170), 'tiles', scale_m=0.6,
                          contrast=0.07,
                          second_bgr=srgb(160, 150, 130), specular=0.6, shininess=60,
                          reflectivity=0.12)
GREY_CARPET = Material('grey_carpet', srgb(96, 98, 104), 'carpet', contrast=0.18, ir_albedo=0.35)
TERRAZZO = Material('terrazzo', srgb(190, 186, 178), 'concrete', scale_m=3.0, contrast=0.12,
                    second_bgr=srgb(150, 146, 140), specular=0.25, shininess=50, reflectivity=0.06)
LINOLEUM_GREEN = Material('linoleum_green', srgb(120, 150, 130), 'paint', contrast=0.05,
                          specular=0.3, shininess=50, reflectivity=0.05)
CONCRETE_PAVING = Material('concrete_paving', srgb(176, 168, 150), 'concrete', scale_m=1.0,
                           contrast=0.14,
                           second_bgr=srgb(120, 114, 100))
TERRAIN = Material('terrain', srgb(140, 122, 96), 'terrain', contrast=0.25,
                   second_bgr=srgb(96, 120, 60))
RUG = Material('rug', srgb(150, 64, 52), 'carpet', contrast=0.2)

# Walls and ceilings
BEIGE_PAINT = Material('beige_paint', srgb(222, 208, 184), 'paint', contrast=0.05)
WHITE_PAINT = Material('white_paint', srgb(232, 232, 226), 'paint', contrast=0.04)
LIGHT_GREY_PAINT = Material('light_grey_paint', srgb(200, 200, 196), 'paint', contrast=0.05)
PALE_BLUE_PAINT = Material('pale_blue_paint', srgb(176, 198, 214), 'paint', contrast=0.04)
SAND_RENDER = Material('sand_render', srgb(186, 176, 156), 'concrete', scale_m=2.5, contrast=0.12,
                       second_bgr=srgb(150, 140, 124))
BRICK_RED = Material('brick_red', srgb(150, 80, 60), 'tiles', scale_m=0.08, contrast=0.15,
                     second_bgr=srgb(170, 165, 155))
CEILING = Material('ceiling', srgb(238, 238, 236), 'paint', contrast=0.02)

# Doors and door-like things
DOOR_OAK = Material('door_oak', srgb(150, 100, 60), 'wood', contrast=0.18, specular=0.1)
DOOR_DARK_WOOD = Material('door_dark_wood', srgb(96, 62, 40), 'wood', contrast=0.15, specular=0.1,
                          ir_albedo=0.3)
DOOR_GREY_BLUE = Material('door_grey_blue', srgb(110, 130, 150), 'paint', contrast=0.03,
                          specular=0.15)
DOOR_LIGHT_GREY = Material('door_light_grey', srgb(186, 186, 180), 'paint', contrast=0.03,
                           specular=0.15)
DOOR_WHITE = Material('door_white', srgb(240, 240, 236), 'paint', contrast=0.02, specular=0.2)
DOOR_RED = Material('door_red', srgb(150, 40, 36), 'paint', contrast=0.03, specular=0.2)
FRAME_WHITE = Material('frame_white', srgb(245, 245, 242), 'paint', contrast=0.02, specular=0.2)
FRAME_STEEL = Material('frame_steel', srgb(120, 122, 126), 'paint', contrast=0.03, specular=0.4)
HANDLE = Material('handle', srgb(190, 190, 195), 'plain', specular=1.0, shininess=80)
# painted, door-coloured
PATCH_OAK = Material('patch_oak', srgb(150, 100, 60), 'paint', contrast=0.05)
WARDROBE_OAK = Material('wardrobe_oak', srgb(156, 106, 66), 'wood', contrast=0.15)
CUPBOARD_WHITE = Material('cupboard_white', srgb(226, 224, 218), 'paint', contrast=0.03,
                          specular=0.2)
PICTURE = Material('picture', srgb(128, 128, 128), 'picture')
PICTURE_FRAME = Material('picture_frame', srgb(40, 36, 32), 'plain', ir_albedo=0.1)

# Windows
WINDOW_PANE = Material('window_pane', srgb(205, 222, 240), 'plain', emissive=2.2,
                       depth_return=False,
                       ir_albedo=0.0)
WINDOW_PANE_DIM = Material('window_pane_dim', srgb(150, 160, 175), 'plain', emissive=0.8,
                           depth_return=False, ir_albedo=0.0)
WINDOW_FRAME = Material('window_frame', srgb(236, 236, 232), 'paint', contrast=0.02)

# Furniture and obstacles
SOFA_BLUE = Material('sofa_blue', srgb(70, 86, 120), 'fabric', contrast=0.12)
TABLE_TOP = Material('table_top', srgb(200, 180, 150), 'wood', contrast=0.1, specular=0.2)
TABLE_WHITE = Material('table_white', srgb(230, 230, 226), 'paint', contrast=0.02, specular=0.2)
STEEL_LEGS = Material('steel_legs', srgb(60, 62, 66), 'plain', specular=0.5, ir_albedo=0.25)
CHAIR_BLACK = Material('chair_black', srgb(34, 34, 36), 'fabric', contrast=0.1, ir_albedo=0.08)
CHAIR_RED = Material('chair_red', srgb(170, 50, 40), 'plain', specular=0.3)
CARDBOARD = Material('cardboard', srgb(170, 130, 85), 'paint', contrast=0.08)
BIN_GREY = Material('bin_grey', srgb(110, 110, 110), 'plain', specular=0.2)
PLANT_POT = Material('plant_pot', srgb(150, 80, 50), 'plain')
LEAVES = Material('leaves', srgb(60, 110, 50), 'carpet', contrast=0.4)
BOOKCASE = Material('bookcase', srgb(120, 90, 60), 'wood', contrast=0.2)
BENCH_WOOD = Material('bench_wood', srgb(130, 95, 60), 'planks', scale_m=0.1, contrast=0.2,
                      second_bgr=srgb(60, 45, 30))
TRUNK = Material('trunk', srgb(90, 70, 50), 'wood', contrast=0.3)
HEDGE = Material('hedge', srgb(80, 112, 56), 'carpet', contrast=0.35)
STONE_WALL = Material('stone_wall', srgb(150, 140, 125), 'concrete', scale_m=0.4, contrast=0.2,
                      second_bgr=srgb(110, 104, 94))
POST_GREY = Material('post_grey', srgb(80, 84, 88), 'plain', specular=0.3)

# People
SHIRT_RED = Material('shirt_red', srgb(150, 40, 40), 'fabric', contrast=0.08)
SHIRT_GREEN = Material('shirt_green', srgb(60, 120, 80), 'fabric', contrast=0.08)
SHIRT_WHITE = Material('shirt_white', srgb(220, 220, 215), 'fabric', contrast=0.05)
JEANS = Material('jeans', srgb(46, 56, 86), 'fabric', contrast=0.1)
TROUSERS_BLACK = Material('trousers_black', srgb(30, 30, 32), 'fabric', contrast=0.1,
                          ir_albedo=0.12)
SKIN = Material('skin', srgb(220, 170, 140), 'plain')
WEARER_TROUSERS = Material('wearer_trousers', srgb(52, 60, 80), 'fabric', contrast=0.1)
WEARER_SHIRT = Material('wearer_shirt', srgb(90, 100, 110), 'fabric', contrast=0.08)

# Added for the later cases
LAMP_PANEL = Material('lamp_panel', srgb(250, 250, 245), 'plain', emissive=4.0, depth_return=False)
LAMP_SHADE = Material('lamp_shade', srgb(240, 220, 180), 'fabric', contrast=0.05, emissive=1.5)
VENDING_RED = Material('vending_red', srgb(170, 30, 36), 'plain', specular=0.5, shininess=60)
SOFA_DARK = Material('sofa_dark', srgb(60, 56, 54), 'fabric', contrast=0.12, ir_albedo=0.2)
BOULDER = Material('boulder', srgb(128, 124, 118), 'concrete', scale_m=0.3, contrast=0.3,
                   second_bgr=srgb(90, 88, 84))
PLINTH_DARK = Material('plinth_dark', srgb(50, 40, 34), 'plain', ir_albedo=0.15)

# The floor cases of floor_cases.py
CHECKER_TILES = Material('checker_tiles', srgb(226, 224, 216), 'checker', scale_m=0.4,
                         contrast=0.05,
                         second_bgr=srgb(36, 36, 40), specular=0.15, shininess=50)
DARK_CARPET = Material('dark_carpet', srgb(66, 50, 46), 'carpet', contrast=0.2, ir_albedo=0.24)
DARK_GRANITE = Material('dark_granite', srgb(104, 100, 98), 'concrete', scale_m=0.8, contrast=0.1,
                        second_bgr=srgb(80, 76, 74), specular=0.7, shininess=80, reflectivity=0.3)
RUG_BORDER = Material('rug_border', srgb(40, 52, 96), 'carpet', contrast=0.15)
RUG_FIELD = Material('rug_field', srgb(172, 120, 84), 'carpet', contrast=0.25)
PALE_LINOLEUM = Material('pale_linoleum', srgb(196, 196, 190), 'paint', contrast=0.04,
                         specular=0.2, shininess=40)
BEIGE_FLOOR = Material('beige_floor', srgb(214, 200, 176), 'concrete', scale_m=0.9, contrast=0.05,
                       second_bgr=srgb(200, 186, 164))
TAUPE_PAINT = Material('taupe_paint', srgb(150, 140, 128), 'paint', contrast=0.05)
