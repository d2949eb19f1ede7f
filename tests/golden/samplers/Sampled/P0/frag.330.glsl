#version 330

uniform sampler2D diffuseSampler;
uniform sampler2D detailSampler;
uniform sampler2D normalSampler;
uniform samplerCube environmentSampler;
uniform sampler2D lookupSampler;

in vec2 v_TEXCOORD0;
in vec3 v_TEXCOORD1;
in vec3 v_TEXCOORD2;
layout(location = 0) out vec4 o_COLOR0;

void main()
{
    vec4 _170 = texture(diffuseSampler, v_TEXCOORD0);
    o_COLOR0 = (_170 * texture(detailSampler, v_TEXCOORD0 * 8.0) + (texture(environmentSampler, reflect(normalize(v_TEXCOORD2), normalize((v_TEXCOORD1 + (texture(normalSampler, v_TEXCOORD0).xyz * 2.0)) - vec3(1.0)))) * 0.25)) + (texture(lookupSampler, vec2(_170.x, 0.5)) * 0.100000001490116119384765625);
}

