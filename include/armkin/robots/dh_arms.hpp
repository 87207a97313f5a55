#pragma once
// Industrial arms from their published standard DH tables (see data/robots/dh_tables.md).
#include "armkin/io/dh.hpp"
#include "armkin/model.hpp"

namespace armkin {

/// PUMA 560, standard DH of Corke & Armstrong-Helouvry (1994), d1 = 0, joint limits of Wang &
/// Chen (1991). Tool frame = DH frame {6}. FK(0) puts the tool at (0.4521, -0.15005, 0.4318) m.
DhTable puma560_dh_table();

/// The PUMA 560 model of puma560_dh_table() with the link inertias of Armstrong, Khatib and
/// Burdick (1986) as Corke's Robotics Toolbox lists them (mdl_puma560.m): link masses 0, 17.4,
/// 4.8, 0.82, 0.34, 0.09 kg, each in its DH frame {i}. Motor and gear inertias are left out.
Model make_puma560_model();

/// Stanford (Scheinman) arm, standard DH, prismatic joint 3 (0.3048 .. 1.27 m, theta3 = -pi/2),
/// a3 = 0 as in Corke's mdl_stanford.m. FK(0) puts the tool at (0, 0.154, 0.675) m.
DhTable stanford_arm_dh_table();

/// Universal Robots UR5 (CB3, series 3), UR's standard DH; limits +-2 pi, elbow +-pi.
/// Its base frame is Rz(pi) from the ROS ur_description base_link.
DhTable ur5_dh_table();

/// Universal Robots UR5e, UR's standard DH; limits +-2 pi, elbow +-pi.
DhTable ur5e_dh_table();

}  // namespace armkin
