#version 330
#if defined(GL_EXT_control_flow_attributes)
#extension GL_EXT_control_flow_attributes : require
#define SPIRV_CROSS_FLATTEN [[flatten]]
#define SPIRV_CROSS_BRANCH [[dont_flatten]]
#define SPIRV_CROSS_UNROLL [[unroll]]
#define SPIRV_CROSS_LOOP [[dont_unroll]]
#else
#define SPIRV_CROSS_FLATTEN
#define SPIRV_CROSS_BRANCH
#define SPIRV_CROSS_UNROLL
#define SPIRV_CROSS_LOOP
#endif

layout(std140) uniform Globals
{
    layout(row_major) mat4 worldViewProj;
    float lantern_useTint;
    float lantern_bandCount;
    vec3 tint;
    vec2 lantern_gridSize;
    vec4 palette[4];
    vec4 lantern_pixel_offset;
} globals;

in vec3 v_TEXCOORD0;
in vec2 v_TEXCOORD1;
layout(location = 0) out vec4 o_COLOR0;
bool useTint;
int bandCount;

void main()
{
    useTint = globals.lantern_useTint != 0.0;
    bandCount = int(globals.lantern_bandCount);
    vec4 _283 = vec4(clamp(v_TEXCOORD0.zzz, vec3(0.0), vec3(1.0)), 1.0);
    vec4 _318;
    SPIRV_CROSS_BRANCH
    if (useTint)
    {
        vec3 _225 = _283.xyz * globals.tint;
        vec4 _299 = _283;
        _299.x = _225.x;
        _299.y = _225.y;
        _299.z = _225.z;
        _318 = _299;
    }
    else
    {
        _318 = _283;
    }
    vec3 _242 = floor(_318.xyz * float(bandCount)) / vec3(float(bandCount));
    vec4 _305 = _318;
    _305.x = _242.x;
    _305.y = _242.y;
    _305.z = _242.z;
    vec3 _256 = _305.xyz * globals.palette[bandCount - 1].xyz;
    vec4 _311 = _305;
    _311.x = _256.x;
    _311.y = _256.y;
    _311.z = _256.z;
    o_COLOR0 = _311 * vec4(fract(v_TEXCOORD1), 1.0, 1.0);
}

