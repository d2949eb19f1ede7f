#version 330

layout(std140) uniform Globals
{
    mat4 worldViewProj;
    layout(row_major) mat4 world;
    mat4 bones[4];
    layout(row_major) mat3 normalMatrix;
    layout(row_major) mat4 viewMatrix;
    vec4 lightDir;
    vec4 lantern_pixel_offset;
} globals;

layout(location = 0) in vec4 a_POSITION0;
layout(location = 2) in vec3 a_NORMAL0;
layout(location = 1) in vec4 a_BLENDWEIGHT0;
layout(location = 5) in vec4 a_BLENDINDICES0;
out vec3 v_TEXCOORD0;
out vec4 v_TEXCOORD1;

mat4 spvWorkaroundRowMajor(mat4 wrap) { return wrap; }
mat3 spvWorkaroundRowMajor(mat3 wrap) { return wrap; }

void main()
{
    vec4 _312 = a_BLENDWEIGHT0;
    vec4 _313 = a_BLENDINDICES0;
    vec3 _326;
    _326 = vec3(0.0);
    for (int _325 = 0; _325 < 4; )
    {
        _326 += ((spvWorkaroundRowMajor(globals.bones[int(_313[_325])]) * a_POSITION0).xyz * _312[_325]);
        _325++;
        continue;
    }
    vec4 _257 = vec4(_326, 1.0);
    vec4 _261 = spvWorkaroundRowMajor(globals.worldViewProj) * _257;
    vec2 _213 = globals.lantern_pixel_offset.xy * (vec2(1.0, 0.9921875) * _261.w) + _261.xy;
    vec4 _322 = _261;
    _322.x = _213.x;
    _322.y = _213.y;
    gl_Position = _322;
    v_TEXCOORD0 = spvWorkaroundRowMajor(globals.normalMatrix) * a_NORMAL0;
    v_TEXCOORD1 = spvWorkaroundRowMajor(globals.viewMatrix) * (spvWorkaroundRowMajor(globals.world) * _257);
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

