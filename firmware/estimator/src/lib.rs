//! Onboard centroidal-momentum estimate (no_std): h_G, the mixed-frame CAM the policies observe, the reference CAM.
#![no_std]
