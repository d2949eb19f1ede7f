#version 330
#ifdef GL_ARB_shading_language_420pack
#extension GL_ARB_shading_language_420pack : require
#endif

layout(binding = 2) uniform sampler2D diffuseSampler;
layout(binding = 3) uniform sampler2D detailSampler;
layout(binding = 1) uniform sampler2D normalSampler;
layout(binding = 4) uniform samplerCube environmentSampler;
layout(binding = 5) uniform sampler2D lookupSampler;

in vec2 v_TEXCOORD0;
in vec3 v_TEXCOORD1;
in vec3 v_TEXCOORD2;
layout(location = 0) out vec4 o_COLOR0;

void main()
{
    vec4 _170 = texture(diffuseSampler, v_TEXCOORD0);
    o_COLOR0 = (_170 * texture(detailSampler, v_TEXCOORD0 * 8.0) + (texture(environmentSampler, reflect(normalize(v_TEXCOORD2), normalize((v_TEXCOORD1 + (texture(normalSampler, v_TEXCOORD0).xyz * 2.0)) - vec3(1.0)))) * 0.25)) + (texture(lookupSampler, vec2(_170.x, 0.5)) * 0.100000001490116119384765625);
}

