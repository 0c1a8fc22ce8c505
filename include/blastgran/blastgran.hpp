#pragma once
// Umbrella header: every public header of blastgran, folder by folder (core, dem, fem, couple,
// pack, diag, model, scene, study, io). tests/cli/umbrella.sh checks that none is left out.
#include <blastgran/version.hpp>

#include <blastgran/core/blocks.hpp>
#include <blastgran/core/error.hpp>
#include <blastgran/core/process.hpp>
#include <blastgran/core/rng.hpp>
#include <blastgran/core/timer.hpp>
#include <blastgran/core/units.hpp>
#include <blastgran/core/vec.hpp>

#include <blastgran/dem/cell_grid.hpp>
#include <blastgran/dem/contact/damping_viscous.hpp>
#include <blastgran/dem/contact/normal_elastic.hpp>
#include <blastgran/dem/contact/normal_hooke.hpp>
#include <blastgran/dem/contact/params.hpp>
#include <blastgran/dem/contact/stored_history.hpp>
#include <blastgran/dem/contact/tangential_coulomb.hpp>
#include <blastgran/dem/contact_law.hpp>
#include <blastgran/dem/contact_list.hpp>
#include <blastgran/dem/engine.hpp>
#include <blastgran/dem/ghosts.hpp>
#include <blastgran/dem/history_carry.hpp>
#include <blastgran/dem/particle_set.hpp>
#include <blastgran/dem/remote_ghosts.hpp>
#include <blastgran/dem/symmetry.hpp>
#include <blastgran/dem/wall.hpp>
#if defined(BLASTGRAN_HAVE_MPI)  // needs <mpi.h> and an MPI library linked by the user
#include <blastgran/core/mpi.hpp>
#include <blastgran/dem/mpi_slabs.hpp>
#endif

#include <blastgran/fem/charge_material.hpp>
#include <blastgran/fem/charge_model.hpp>
#include <blastgran/fem/element_geometry.hpp>
#include <blastgran/fem/jwl.hpp>
#include <blastgran/fem/mesh.hpp>
#include <blastgran/fem/mesh_generators.hpp>
#include <blastgran/fem/radial_charge.hpp>
#include <blastgran/fem/radial_geometry.hpp>
#include <blastgran/fem/solid_strength.hpp>
#include <blastgran/fem/solver.hpp>
#include <blastgran/fem/taylor_wave.hpp>

#include <blastgran/couple/facet_penalty.hpp>
#include <blastgran/couple/penalty_contact.hpp>
#include <blastgran/couple/radial_penalty.hpp>

#include <blastgran/pack/domain.hpp>
#include <blastgran/pack/overlap.hpp>
#include <blastgran/pack/overlap_statistics.hpp>
#include <blastgran/pack/packing_file.hpp>
#include <blastgran/pack/packing_io.hpp>
#include <blastgran/pack/radius_expansion.hpp>
#include <blastgran/pack/size_distribution.hpp>
#include <blastgran/pack/symmetry_images.hpp>

#include <blastgran/diag/compaction_check.hpp>
#include <blastgran/diag/contact.hpp>
#include <blastgran/diag/contact_adapter.hpp>
#include <blastgran/diag/convergence.hpp>
#include <blastgran/diag/fits.hpp>
#include <blastgran/diag/force_chains.hpp>
#include <blastgran/diag/particle_stress.hpp>
#include <blastgran/diag/profile_catch_up.hpp>
#include <blastgran/diag/profiles.hpp>
#include <blastgran/diag/radial_bands.hpp>
#include <blastgran/diag/run_analysis.hpp>
#include <blastgran/diag/space_time_field.hpp>
#include <blastgran/diag/structure.hpp>
#include <blastgran/diag/voronoi.hpp>
#include <blastgran/diag/wave_tracking.hpp>

#include <blastgran/model/blast_compaction.hpp>
#include <blastgran/model/charge.hpp>
#include <blastgran/model/gurney.hpp>
#include <blastgran/model/label.hpp>
#include <blastgran/model/mass_ratio.hpp>
#include <blastgran/model/paper_systems.hpp>
#include <blastgran/model/run_length.hpp>
#include <blastgran/model/scaling.hpp>
#include <blastgran/model/system_model.hpp>
#include <blastgran/model/wave_timing.hpp>

#include <blastgran/scene/buried_blast.hpp>
#include <blastgran/scene/motion_check.hpp>
#include <blastgran/scene/option_table.hpp>
#include <blastgran/scene/run.hpp>
#include <blastgran/scene/run_observer.hpp>
#include <blastgran/scene/run_options.hpp>
#include <blastgran/scene/scene_options.hpp>
#include <blastgran/scene/sector.hpp>
#include <blastgran/scene/snapshot.hpp>

#include <blastgran/study/claim_rules.hpp>
#include <blastgran/study/claims.hpp>
#include <blastgran/study/job_runner.hpp>
#if defined(BLASTGRAN_HAVE_MPI)  // needs <mpi.h> and an MPI library linked by the user
#include <blastgran/study/mpi_pool.hpp>
#endif
#include <blastgran/study/paper_comparison.hpp>
#include <blastgran/study/study_claims.hpp>
#include <blastgran/study/study_metrics.hpp>
#include <blastgran/study/sweep_folder.hpp>
#include <blastgran/study/sweep_table.hpp>
#include <blastgran/study/sweep_table_read.hpp>

#include <blastgran/io/atomic_file.hpp>
#include <blastgran/io/checkpoint.hpp>
#include <blastgran/io/csv.hpp>
#include <blastgran/io/gzip.hpp>
#include <blastgran/io/hdf5.hpp>
#include <blastgran/io/json.hpp>
#include <blastgran/io/json_read.hpp>
#include <blastgran/io/lammps_data.hpp>
#include <blastgran/io/output_folder.hpp>
#include <blastgran/io/printable.hpp>
#include <blastgran/io/read_file.hpp>
#include <blastgran/io/svg_plot.hpp>
#include <blastgran/io/vtk.hpp>
