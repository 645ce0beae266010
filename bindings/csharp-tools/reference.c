/* Prints Γ computed through the C ABI, for the C# tests to compare against what they get
 * through P/Invoke (same library, same inputs: the values must agree to the last bit, so any
 * marshalling or struct-layout error shows). Columns:
 *   model,turbidity,height_m,elevation_rad,camera,distance_m,gamma_r,gamma_g,gamma_b
 * With the argument "layout": the C compiler's sizeof and offsetof of every field of the
 * header's structs, for the C# mirrors' Marshal.SizeOf / Marshal.OffsetOf. Columns:
 *   struct,field,offset,size   (field "" = the whole struct: offset 0, size = sizeof) */
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aerial/aerial.h"

#define CHECK(call)                                                                        \
  do {                                                                                     \
    aerial_status s_ = (call);                                                             \
    if (s_ != AERIAL_OK) {                                                                 \
      fprintf(stderr, "%s: %s: %s\n", #call, aerial_status_name(s_), aerial_last_error()); \
      return 1;                                                                            \
    }                                                                                      \
  } while (0)

#define S(t) printf("%s,,0,%zu\n", #t, sizeof(t))
#define F(t, f) printf("%s,%s,%zu,%zu\n", #t, #f, offsetof(t, f), sizeof(((t*)0)->f))

static void print_layout(void) {
  printf("struct,field,offset,size\n");
  S(aerial_atmosphere);
  F(aerial_atmosphere, struct_size); F(aerial_atmosphere, turbidity);
  F(aerial_atmosphere, observer_height_m); F(aerial_atmosphere, model);
  S(aerial_direction);
  F(aerial_direction, zenith_rad); F(aerial_direction, azimuth_rad);
  S(aerial_context_options);
  F(aerial_context_options, struct_size); F(aerial_context_options, wavelength_step_nm);
  F(aerial_context_options, thread_count); F(aerial_context_options, max_image_pixels);
  S(aerial_camera_info);
  F(aerial_camera_info, struct_size); F(aerial_camera_info, name); F(aerial_camera_info, source);
  F(aerial_camera_info, wavelength_min_nm); F(aerial_camera_info, wavelength_max_nm);
  S(aerial_lut_desc);
  F(aerial_lut_desc, struct_size); F(aerial_lut_desc, layout); F(aerial_lut_desc, width);
  F(aerial_lut_desc, height); F(aerial_lut_desc, texel_format); F(aerial_lut_desc, max_distance_m);
  F(aerial_lut_desc, turbidity_min); F(aerial_lut_desc, turbidity_max);
  F(aerial_lut_desc, elevation_min_rad); F(aerial_lut_desc, elevation_max_rad);
  F(aerial_lut_desc, row_order);
  S(aerial_image_view);
  F(aerial_image_view, data); F(aerial_image_view, width); F(aerial_image_view, height);
  F(aerial_image_view, stride_bytes); F(aerial_image_view, format); F(aerial_image_view, transfer);
  S(aerial_projection);
  F(aerial_projection, struct_size); F(aerial_projection, kind); F(aerial_projection, width);
  F(aerial_projection, height); F(aerial_projection, fov_rad); F(aerial_projection, north_rad);
  F(aerial_projection, camera_matrix); F(aerial_projection, distortion);
  F(aerial_projection, rotation);
  S(aerial_sun_query);
  F(aerial_sun_query, struct_size); F(aerial_sun_query, unix_time_s);
  F(aerial_sun_query, latitude_deg); F(aerial_sun_query, longitude_deg);
  F(aerial_sun_query, elevation_m); F(aerial_sun_query, pressure_mbar);
  F(aerial_sun_query, temperature_c); F(aerial_sun_query, delta_t_s);
  S(aerial_sun_position);
  F(aerial_sun_position, struct_size); F(aerial_sun_position, zenith_rad);
  F(aerial_sun_position, azimuth_rad); F(aerial_sun_position, apparent_zenith_rad);
  S(aerial_estimate_options);
  F(aerial_estimate_options, struct_size); F(aerial_estimate_options, sample_count);
  F(aerial_estimate_options, seed); F(aerial_estimate_options, robust_mode);
  F(aerial_estimate_options, ransac_iterations); F(aerial_estimate_options, ransac_threshold);
  F(aerial_estimate_options, refine_sun); F(aerial_estimate_options, min_elevation_rad);
  F(aerial_estimate_options, sun_exclusion_rad); F(aerial_estimate_options, saturation_level);
  F(aerial_estimate_options, dark_level); F(aerial_estimate_options, turbidity_min);
  F(aerial_estimate_options, turbidity_max); F(aerial_estimate_options, luminance_weights);
  F(aerial_estimate_options, sky_mask); F(aerial_estimate_options, sky_model);
  F(aerial_estimate_options, ground_albedo); F(aerial_estimate_options, sun_search_rad);
  F(aerial_estimate_options, circumsolar_rad); F(aerial_estimate_options, poor_fit_residual_rms);
  F(aerial_estimate_options, poor_fit_inlier_fraction);
  F(aerial_estimate_options, poor_fit_sun_moved_rad);
  S(aerial_estimate_result);
  F(aerial_estimate_result, struct_size); F(aerial_estimate_result, turbidity);
  F(aerial_estimate_result, turbidity_sigma); F(aerial_estimate_result, termination);
  F(aerial_estimate_result, iterations); F(aerial_estimate_result, initial_cost);
  F(aerial_estimate_result, final_cost); F(aerial_estimate_result, samples_used);
  F(aerial_estimate_result, inliers); F(aerial_estimate_result, robust_used);
  F(aerial_estimate_result, flags); F(aerial_estimate_result, sun);
  F(aerial_estimate_result, airlight_rgb); F(aerial_estimate_result, sky_model);
  F(aerial_estimate_result, circumsolar_excluded); F(aerial_estimate_result, ground_albedo);
  F(aerial_estimate_result, attenuation_turbidity);
  F(aerial_estimate_result, attenuation_turbidity_sigma); F(aerial_estimate_result, residual_rms);
  F(aerial_estimate_result, model_sigma);
  S(aerial_tracker_options);
  F(aerial_tracker_options, struct_size); F(aerial_tracker_options, process_noise_per_sqrt_s);
  F(aerial_tracker_options, measurement_sigma_min); F(aerial_tracker_options, sky_change_threshold);
  F(aerial_tracker_options, probe_count); F(aerial_tracker_options, sun_change_rad);
  F(aerial_tracker_options, max_skip_s); F(aerial_tracker_options, lut_tolerance);
  F(aerial_tracker_options, lut_max_distance_m); F(aerial_tracker_options, observer_height_m);
  F(aerial_tracker_options, model); F(aerial_tracker_options, reset_sigma);
  F(aerial_tracker_options, airlight_time_constant_s);
  F(aerial_tracker_options, airlight_outlier_ratio);
  S(aerial_tracker_result);
  F(aerial_tracker_result, struct_size); F(aerial_tracker_result, turbidity);
  F(aerial_tracker_result, turbidity_sigma); F(aerial_tracker_result, estimated);
  F(aerial_tracker_result, sky_changed); F(aerial_tracker_result, lut_rebuilt);
  F(aerial_tracker_result, lut_turbidity); F(aerial_tracker_result, estimate);
  F(aerial_tracker_result, attenuation_turbidity);
  F(aerial_tracker_result, attenuation_turbidity_sigma);
  F(aerial_tracker_result, atmosphere); F(aerial_tracker_result, sky_model);
  F(aerial_tracker_result, airlight_valid); F(aerial_tracker_result, airlight_rgb);
  S(aerial_sky_render_desc);
  F(aerial_sky_render_desc, struct_size); F(aerial_sky_render_desc, turbidity);
  F(aerial_sky_render_desc, sun); F(aerial_sky_render_desc, exposure);
  F(aerial_sky_render_desc, projection); F(aerial_sky_render_desc, sky_model);
  F(aerial_sky_render_desc, ground_albedo);
  S(aerial_render_options);
  F(aerial_render_options, struct_size); F(aerial_render_options, exact);
  F(aerial_render_options, thread_count); F(aerial_render_options, airlight_rgb);
  F(aerial_render_options, airlight_ring_rgb); F(aerial_render_options, airlight_ring_count);
  F(aerial_render_options, view_azimuth); F(aerial_render_options, mask);
  F(aerial_render_options, remove_gamma_floor); F(aerial_render_options, target_airlight_rgb);
  F(aerial_render_options, remove_fail_below_floor);
  S(aerial_render_report);
  F(aerial_render_report, struct_size); F(aerial_render_report, pixels_processed);
  F(aerial_render_report, pixels_skipped); F(aerial_render_report, skip_distance_m);
  F(aerial_render_report, pixels_below_floor);
}

int main(int argc, char** argv) {
  if (argc > 1 && strcmp(argv[1], "layout") == 0) {
    print_layout();
    return 0;
  }
  const char* cameras[] = {"srgb", "canon-eos-5d-mark-ii", "nikon-d5100"};
  const double turbidities[] = {1.0, 2.5, 7.0};
  const double heights[] = {0.0, 800.0};
  const double elevations[] = {0.0, 0.25};
  const double distances[] = {0.0, 10.0, 750.0, 5000.0, 23456.7, 100000.0};
  const int nd = (int)(sizeof distances / sizeof distances[0]);
  printf("model,turbidity,height_m,elevation_rad,camera,distance_m,gamma_r,gamma_g,gamma_b\n");
  aerial_context* ctx = NULL;
  CHECK(aerial_context_create(NULL, &ctx));
  for (int c = 0; c < 3; ++c) {
    CHECK(aerial_context_set_camera(ctx, cameras[c]));
    for (int model = 0; model < 3; ++model)
      for (int t = 0; t < 3; ++t)
        for (int h = 0; h < 2; ++h)
          for (int e = 0; e < 2; ++e) {
            aerial_atmosphere atm;
            CHECK(aerial_atmosphere_defaults(&atm));
            atm.turbidity = turbidities[t];
            atm.observer_height_m = heights[h];
            atm.model = model;
            double g[3 * 6];
            CHECK(aerial_attenuation(ctx, &atm, elevations[e], distances, nd, g));
            for (int i = 0; i < nd; ++i)
              printf("%d,%.17g,%.17g,%.17g,%s,%.17g,%.17g,%.17g,%.17g\n", model, atm.turbidity,
                     atm.observer_height_m, elevations[e], cameras[c], distances[i], g[3 * i],
                     g[3 * i + 1], g[3 * i + 2]);
          }
  }
  aerial_context_destroy(ctx);
  return 0;
}
