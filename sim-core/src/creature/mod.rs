//! The creature: its genotype (section 3), developed into a phenotype (Figure
//! 3), driven by its controllers (equation 1) and, in stage 2, its brain
//! (section 7.1); Table 1's ranges, and the random creatures drawn within them.
pub mod brain;
pub mod controller;
pub mod development;
pub mod gene_ranges;
pub mod genotype;
pub mod random;
pub mod table1;
