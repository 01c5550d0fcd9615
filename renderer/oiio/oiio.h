#pragma once
// The image code on OpenImageIO (core/image_plugin.h): what the plugin's
// ImagePlugin calls. Only renderer/oiio/ includes OpenImageIO's headers.
#include "core/image_plugin.h"

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace glanz::oiio {

CompareReport compare(const CompareOptions& options, std::vector<unsigned char>* difference);
std::vector<unsigned char> ies_plot(const IesProfile& profile, int size,
                                    const std::function<double(double, double)>& intensity,
                                    const std::filesystem::path& path);
std::unique_ptr<TextureSampler> texture_sampler();
bool texture_header(const Material& m, ImagePlugin::TextureHeader& header, std::string& why);

}  // namespace glanz::oiio
