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

const vec2 _61[5] = vec2[](vec2(-2.0, 0.0), vec2(-1.0, 0.0), vec2(0.0), vec2(1.0, 0.0), vec2(2.0, 0.0));
const float _81[5] = float[](0.0625, 0.25, 0.375, 0.25, 0.0625);

layout(std140) uniform Globals
{
    vec2 texelSize;
    vec4 lantern_pixel_offset;
} globals;

uniform sampler2D sourceSampler;

in vec2 v_TEXCOORD0;
layout(location = 0) out vec4 o_COLOR0;
vec3 luma;

void main()
{
    luma = vec3(0.2989999949932098388671875, 0.58700001239776611328125, 0.114000000059604644775390625);
    vec4 _181;
    _181 = vec4(0.0);
    SPIRV_CROSS_UNROLL
    for (int _180 = 0; _180 < 5; )
    {
        _181 += (texture(sourceSampler, _61[_180].yx * globals.texelSize + v_TEXCOORD0) * _81[_180]);
        _180++;
        continue;
    }
    float _172 = dot(_181.xyz, luma);
    o_COLOR0 = vec4(_172, _172, _172, _181.w);
}

