#include "pcl_gaml/synth/user_meshes.h"

#include <assimp/Importer.hpp>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <sstream>

#include "generators.h"
#include "pcl_gaml/error.h"
#include "pcl_gaml/io/off.h"
#include "pcl_gaml/io/ply.h"
#include "pcl_gaml/io/texture_colours.h"

namespace pcl_gaml::synth {

namespace {

namespace fs = std::filesystem;

std::string lowerExtension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

Eigen::Vector3f clamp01(float r, float g, float b) {
  return Eigen::Vector3f(r, g, b).cwiseMax(0.f).cwiseMin(1.f);
}

/// Mean colour (RGB in [0, 1]) of an 8-bit BGR image (as textureImage gives); nullopt when empty.
std::optional<Eigen::Vector3f> meanColor(const cv::Mat& bgr) {
  if (bgr.empty()) return std::nullopt;
  const cv::Scalar s = cv::mean(bgr);
  return clamp01(float(s[2] / 255.0), float(s[1] / 255.0), float(s[0] / 255.0));
}

/// The material's diffuse or base-colour texture as 8-bit BGR: an embedded one ("*0" or by
/// name) or a file next to the mesh, read by OpenCV. Empty when there is none or OpenCV
/// cannot read it. Images per texture path are cached in `cache`.
cv::Mat textureImage(const aiScene& scene, const aiMaterial& mat, const std::string& mesh_path,
                     std::map<std::string, cv::Mat>& cache) {
  for (const aiTextureType type : {aiTextureType_DIFFUSE, aiTextureType_BASE_COLOR}) {
    if (mat.GetTextureCount(type) == 0) continue;
    aiString tex_path;
    if (mat.GetTexture(type, 0, &tex_path) != AI_SUCCESS || tex_path.length == 0) continue;
    const std::string key = tex_path.C_Str();
    if (auto it = cache.find(key); it != cache.end()) {
      if (!it->second.empty()) return it->second;
      continue;
    }
    cv::Mat image;
    if (const aiTexture* emb = scene.GetEmbeddedTexture(key.c_str())) {
      if (emb->mHeight == 0) {  // compressed (png, jpg, ...): mWidth bytes
        const cv::Mat bytes(1, static_cast<int>(emb->mWidth), CV_8U, const_cast<aiTexel*>(emb->pcData));
        image = cv::imdecode(bytes, cv::IMREAD_COLOR);
      } else {  // raw BGRA texels
        const cv::Mat texels(static_cast<int>(emb->mHeight), static_cast<int>(emb->mWidth), CV_8UC4,
                             const_cast<aiTexel*>(emb->pcData));
        cv::cvtColor(texels, image, cv::COLOR_BGRA2BGR);
      }
    } else if (const std::string file = io::fileBesideMesh(mesh_path, key); !file.empty()) {
      image = cv::imread(file, cv::IMREAD_COLOR);
    }
    if (!image.empty() && image.depth() != CV_8U)
      image.convertTo(image, CV_8U, image.depth() == CV_16U ? 1.0 / 257.0 : 255.0);
    cache[key] = image;
    if (!image.empty()) return image;
  }
  return cv::Mat();
}

/// Per-vertex colours of an Assimp mesh from its texture, mapped by its first texture
/// coordinates (io::textureVertexColours).
std::vector<Eigen::Vector3f> bakeTexture(const aiMesh& am, const cv::Mat& tex, const Eigen::Vector3f& fallback) {
  std::vector<Eigen::Vector3f> vertices(am.mNumVertices);
  std::vector<Eigen::Vector2f> uvs(am.mNumVertices);
  for (unsigned v = 0; v < am.mNumVertices; ++v) {
    vertices[v] = Eigen::Vector3f(am.mVertices[v].x, am.mVertices[v].y, am.mVertices[v].z);
    uvs[v] = Eigen::Vector2f(am.mTextureCoords[0][v].x, am.mTextureCoords[0][v].y);
  }
  std::vector<Eigen::Vector3i> faces;
  for (unsigned f = 0; f < am.mNumFaces; ++f) {
    const aiFace& face = am.mFaces[f];
    if (face.mNumIndices == 3)
      faces.emplace_back(static_cast<int>(face.mIndices[0]), static_cast<int>(face.mIndices[1]),
                         static_cast<int>(face.mIndices[2]));
  }
  return io::textureVertexColours(vertices, faces, uvs, tex, fallback);
}

/// The colour a material gives its faces, nullopt for Assimp's default material (the file
/// named none) without a texture.
std::optional<Eigen::Vector3f> materialColor(const aiScene& scene, const aiMaterial& mat, const std::string& mesh_path,
                                             bool materials_in_format, std::map<std::string, cv::Mat>& cache) {
  if (auto t = meanColor(textureImage(scene, mat, mesh_path, cache))) return t;
  // Assimp gives a file without materials one named AI_DEFAULT_MATERIAL_NAME (STL, OBJ
  // without .mtl) or, for PLY and OFF, which have no materials at all, an unnamed one, with
  // a made-up grey or white: not a colour of the file. (glTF materials may be unnamed.)
  aiString name;
  const bool named = mat.Get(AI_MATKEY_NAME, name) == AI_SUCCESS && name.length > 0;
  if ((named && std::string(name.C_Str()) == AI_DEFAULT_MATERIAL_NAME) || (!named && !materials_in_format))
    return std::nullopt;
  aiColor4D c;
  if (mat.Get(AI_MATKEY_COLOR_DIFFUSE, c) == AI_SUCCESS) return clamp01(c.r, c.g, c.b);
  if (mat.Get(AI_MATKEY_BASE_COLOR, c) == AI_SUCCESS) return clamp01(c.r, c.g, c.b);
  return std::nullopt;
}

std::string formatMetres(double v) {
  std::ostringstream s;
  s.precision(3);
  s << v << " m";
  return s.str();
}

}  // namespace

MeshTextures meshTexturesFromName(const std::string& name) {
  if (name == "mapped") return MeshTextures::kMapped;
  if (name == "mean") return MeshTextures::kMean;
  throw InvalidInput("mesh textures must be mapped or mean, got '" + name + "'");
}

bool isMeshFile(const std::string& path) {
  // Formats that hold surface meshes; the intersection with what this Assimp build imports.
  static const char* const kMeshExtensions[] = {".obj", ".ply", ".stl", ".off", ".dae", ".3ds", ".glb",
                                                ".gltf", ".fbx", ".ac", ".ac3d", ".x", ".3mf", ".lwo",
                                                ".ase", ".ms3d", ".blend", ".dxf", ".ifc", ".nff"};
  const std::string ext = lowerExtension(path);
  if (std::find(std::begin(kMeshExtensions), std::end(kMeshExtensions), ext) == std::end(kMeshExtensions)) return false;
  static const Assimp::Importer importer;
  return importer.IsExtensionSupported(ext.c_str());
}

namespace {

// PLY and OFF through the project's own readers (io::readPly, the one BOP models use, and
// io::readOff; both fuzzed), not Assimp's: Assimp 5.2's PLY and OFF loaders crash inside
// Importer::ReadFile on some corrupt files (SEGVs found by fuzzing, before the scene reaches
// us). Triangles that repeat a vertex are dropped, as Assimp's FindDegenerates would;
// normals are recomputed like every format's.
TriangleMesh readOwnFormat(const std::string& path, float scale, bool off, MeshTextures textures) {
  // (A .ply texture was not read before session 28: kMean keeps it so.)
  TriangleMesh mesh = off ? io::readOff(path) : io::readPly(path, textures == MeshTextures::kMapped);
  for (size_t v = 0; v < mesh.vertices.size(); ++v) {
    if (!mesh.vertices[v].allFinite())
      throw FormatError(path, "vertices", "vertex " + std::to_string(v) + " is not finite");
    mesh.vertices[v] *= scale;
  }
  mesh.normals.clear();
  std::vector<Eigen::Vector3i> faces;
  for (const Eigen::Vector3i& f : mesh.faces)
    if (f[0] != f[1] && f[1] != f[2] && f[0] != f[2]) faces.push_back(f);
  mesh.faces = std::move(faces);
  return mesh;
}

// Any format Assimp imports: its meshes' triangles, vertex colours or material colours.
TriangleMesh readWithAssimp(const std::string& path, float scale, MeshTextures textures) {
  std::error_code ec;
  Assimp::Importer importer;
  // Read as it is first: the vertices are checked before JoinIdenticalVertices, which
  // merges a NaN vertex into another one, and the face indices before any step uses them.
  // (Not aiProcess_ValidateDataStructure: Assimp 5.2's OBJ loader makes meshes with lines
  // among the faces that it then refuses; the lines are dropped below.)
  const aiScene* scene = importer.ReadFile(path, 0);
  if (scene == nullptr) throw IoError(path, std::string("Assimp could not read it: ") + importer.GetErrorString());
  for (unsigned i = 0; i < scene->mNumMeshes; ++i) {
    const aiMesh* am = scene->mMeshes[i];
    for (unsigned v = 0; v < am->mNumVertices; ++v) {
      const aiVector3D& p = am->mVertices[v];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        throw FormatError(path, "vertices",
                          "vertex " + std::to_string(v) + " of mesh " + std::to_string(i) + " is not finite");
    }
    unsigned types = 0;
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const unsigned n = am->mFaces[f].mNumIndices;
      if (n == 0 || am->mFaces[f].mIndices == nullptr)
        throw FormatError(path, "faces", "face " + std::to_string(f) + " of mesh " + std::to_string(i) + " has no vertices");
      types |= n == 1 ? aiPrimitiveType_POINT : n == 2 ? aiPrimitiveType_LINE : n == 3 ? aiPrimitiveType_TRIANGLE
                                                                                       : aiPrimitiveType_POLYGON;
      for (unsigned k = 0; k < n; ++k)
        if (am->mFaces[f].mIndices[k] >= am->mNumVertices)
          throw FormatError(path, "faces",
                            "face " + std::to_string(f) + " of mesh " + std::to_string(i) + " indexes a missing vertex");
    }
    // The primitive types as the faces have them: a loader that claims polygons for a mesh of
    // triangles only (Assimp 5.2's PLY loader, on a corrupt file) trips an assert of
    // aiProcess_Triangulate that aborts. The importer owns the scene; it is not const.
    const_cast<aiMesh*>(am)->mPrimitiveTypes = types;
  }
  // SortByPType leaves each mesh one primitive type; points, lines and the degenerate
  // triangles FindDegenerates turns into them are skipped below.
  const unsigned flags = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_PreTransformVertices |
                         aiProcess_SortByPType | aiProcess_FindDegenerates;
  scene = importer.ApplyPostProcessing(flags);
  if (scene == nullptr) throw IoError(path, std::string("Assimp could not process it: ") + importer.GetErrorString());

  // First pass: which meshes carry a colour, and is there any at all?
  std::map<std::string, cv::Mat> texture_cache;
  const std::string ext = lowerExtension(path);
  const bool materials_in_format = ext != ".stl";  // (PLY and OFF are read by our own readers)
  std::vector<std::optional<Eigen::Vector3f>> mat_colors(scene->mNumMaterials);
  for (unsigned m = 0; m < scene->mNumMaterials; ++m)
    mat_colors[m] = materialColor(*scene, *scene->mMaterials[m], path, materials_in_format, texture_cache);
  bool any_color = false;
  for (unsigned i = 0; i < scene->mNumMeshes; ++i) {
    const aiMesh* am = scene->mMeshes[i];
    if (am->HasFaces() && (am->HasVertexColors(0) || (am->mMaterialIndex < mat_colors.size() && mat_colors[am->mMaterialIndex])))
      any_color = true;
  }
  const Eigen::Vector3f neutral(0.6f, 0.6f, 0.6f);  // meshes without colour in a coloured scene

  TriangleMesh mesh;
  for (unsigned i = 0; i < scene->mNumMeshes; ++i) {
    const aiMesh* am = scene->mMeshes[i];
    // Only meshes of triangles (SortByPType split off points and lines, whose vertices
    // must not count in the size).
    if (std::none_of(am->mFaces, am->mFaces + am->mNumFaces, [](const aiFace& f) { return f.mNumIndices == 3; }))
      continue;
    const int offset = static_cast<int>(mesh.vertices.size());
    std::optional<Eigen::Vector3f> flat;
    if (am->mMaterialIndex < mat_colors.size()) flat = mat_colors[am->mMaterialIndex];
    // A texture mapped by the mesh's coordinates colours each vertex from the texture near it.
    std::vector<Eigen::Vector3f> mapped;
    if (any_color && textures == MeshTextures::kMapped && !am->HasVertexColors(0) && am->HasTextureCoords(0) &&
        am->mMaterialIndex < scene->mNumMaterials) {
      const cv::Mat tex = textureImage(*scene, *scene->mMaterials[am->mMaterialIndex], path, texture_cache);
      if (!tex.empty()) mapped = bakeTexture(*am, tex, flat ? *flat : neutral);
    }
    for (unsigned v = 0; v < am->mNumVertices; ++v) {
      const aiVector3D& p = am->mVertices[v];
      mesh.vertices.emplace_back(p.x * scale, p.y * scale, p.z * scale);
      if (!any_color) continue;
      if (am->HasVertexColors(0)) {
        const aiColor4D& c = am->mColors[0][v];
        mesh.colors.push_back(clamp01(c.r, c.g, c.b));
      } else if (!mapped.empty()) {
        mesh.colors.push_back(mapped[v]);
      } else {
        mesh.colors.push_back(flat ? *flat : neutral);
      }
    }
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      if (face.mNumIndices != 3) continue;
      mesh.faces.emplace_back(offset + static_cast<int>(face.mIndices[0]), offset + static_cast<int>(face.mIndices[1]),
                              offset + static_cast<int>(face.mIndices[2]));
    }
  }
  return mesh;
}

}  // namespace

TriangleMesh loadUserMesh(const std::string& path, float scale, MeshTextures textures) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw IoError(path, "no such mesh file");
  if (!(scale > 0.f) || !std::isfinite(scale)) throw InvalidInput(path + ": mesh scale must be > 0");
  const std::string ext = lowerExtension(path);
  TriangleMesh mesh = ext == ".ply" || ext == ".off" ? readOwnFormat(path, scale, ext == ".off", textures) : readWithAssimp(path, scale, textures);
  if (mesh.faces.empty()) throw IoError(path, "the file holds no triangles");

  // Unit sanity check on the bounding-box diagonal (O(N), unlike the exact diameter).
  const double size = mesh.boundingBox().diagonal().norm();
  if (size > kMaxUserMeshSize)
    throw InvalidInput(path + ": size (bounding-box diagonal) " + formatMetres(size) + " after scaling is above " +
                       formatMetres(kMaxUserMeshSize) + "; if the file is in millimetres, give --mesh-unit mm");
  if (size < kMinUserMeshSize)
    throw InvalidInput(path + ": size (bounding-box diagonal) " + formatMetres(size) + " after scaling is below " +
                       formatMetres(kMinUserMeshSize) + "; if the file is in metres, give --mesh-unit m");
  mesh.computeVertexNormals();
  mesh.validate(path);
  return mesh;
}

namespace {

/// Loads one user mesh as a SynthObject (centred on its box; a random material from `rng_seed`
/// unless it has colours).
SynthObject makeUserObject(const std::string& file, float scale, int id, std::uint64_t rng_seed,
                           const std::string& category, const UserMeshOptions& options) {
  TexturedMesh tm;
  tm.mesh = loadUserMesh(file, scale, options.textures);
  Rng rng(rng_seed);
  Material m = detail::randomMaterial(rng);
  if (!tm.mesh.colors.empty()) m.pattern = Pattern::Vertex;
  tm.materials.push_back(m);
  tm.face_material.assign(tm.mesh.faces.size(), 0);
  tm.centerAndScale(1.f);
  return makeSynthObject(std::move(tm), id, fs::path(file).stem().string(), category, true, options.grey_models);
}

std::vector<std::string> meshFilesIn(const fs::path& dir, bool recursive) {
  std::vector<std::string> files;
  if (recursive) {
    for (const auto& e : fs::recursive_directory_iterator(dir, fs::directory_options::follow_directory_symlink))
      if (e.is_regular_file() && isMeshFile(e.path().string())) files.push_back(e.path().string());
  } else {
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file() && isMeshFile(e.path().string())) files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string folderName(const std::string& dir) {
  std::string name = fs::path(dir).lexically_normal().filename().string();
  if (name.empty()) name = fs::path(dir).lexically_normal().parent_path().filename().string();
  return name;
}

}  // namespace

std::vector<SynthObject> loadUserCategory(const std::string& dir, float scale, int first_id, std::uint64_t seed,
                                          const UserMeshOptions& options) {
  if (!fs::is_directory(dir)) throw IoError(dir, "mesh folder does not exist");
  const std::vector<std::string> files = meshFilesIn(dir, false);
  if (files.empty()) throw IoError(dir, "no mesh files (.obj, .ply, .stl, .off, .dae, .glb, ...) in the folder");
  const std::string category = folderName(dir);
  std::vector<SynthObject> out;
  for (size_t i = 0; i < files.size(); ++i)
    out.push_back(makeUserObject(files[i], scale, first_id + static_cast<int>(i), hashSeed({seed, i}), category, options));
  return out;
}

std::vector<UserCategoryFiles> listUserMeshes(const std::string& dir) {
  if (!fs::is_directory(dir)) throw IoError(dir, "mesh folder does not exist");
  std::vector<std::string> subdirs;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_directory()) subdirs.push_back(e.path().string());
  std::sort(subdirs.begin(), subdirs.end());
  std::vector<UserCategoryFiles> out;
  if (subdirs.empty()) {
    out.push_back({folderName(dir), meshFilesIn(dir, false)});
    if (out[0].files.empty()) throw IoError(dir, "no mesh files (.obj, .ply, .stl, .off, .dae, .glb, ...) in the folder");
    return out;
  }
  for (const auto& sub : subdirs) {
    UserCategoryFiles c{fs::path(sub).filename().string(), meshFilesIn(sub, true)};
    if (!c.files.empty()) out.push_back(std::move(c));
  }
  if (out.empty()) throw IoError(dir, "no mesh files (.obj, .ply, .stl, .off, .dae, .glb, ...) in its sub-folders");
  return out;
}

std::vector<SynthObject> loadUserCategories(const std::string& dir, float scale, int first_id, std::uint64_t seed,
                                            const UserMeshOptions& options) {
  const std::vector<UserCategoryFiles> cats = listUserMeshes(dir);
  // The flat case is loadUserCategory, materials drawn as before (the same datasets).
  bool flat = true;
  for (const auto& e : fs::directory_iterator(dir)) flat = flat && !e.is_directory();
  if (flat) return loadUserCategory(dir, scale, first_id, seed, options);
  std::vector<SynthObject> out;
  for (const auto& c : cats)
    for (size_t i = 0; i < c.files.size(); ++i)
      out.push_back(makeUserObject(c.files[i], scale, first_id + static_cast<int>(out.size()),
                                   hashSeed({seed, hashString(c.category), i}), c.category, options));
  return out;
}

}  // namespace pcl_gaml::synth
